"""A stage's parameter_schedule in a study: refused paths, the training env alone draws it,
evaluation at fixed values, and a tiny ``uavspec run`` of a scheduled stage."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import numpy as np
import pytest

from uavspec.cli import main
from uavspec.envs.summary import describe_spec
from uavspec.errors import SpecError
from uavspec.study.runner import load_plan
from uavspec.study.trial import env_factory

QUICKSTART = Path(__file__).resolve().parents[2] / "specs" / "quickstart.yaml"
R = "scenario.parameters.R"

SPEC = f"""\
extends: {QUICKSTART}
name: schedule-study
seed: 1
scenario:
  parameters: {{R: 6.0}}
  target:
    spawn: {{kind: annulus, radius: [0, R], height: [2, 6]}}
  agents:
    - name: uav
      dynamics: {{kind: quadrotor, control: velocity, max_speed_xy: 5.0, max_speed_z: 2.0}}
      spawn: {{kind: annulus, radius: [R, R], height: [3, 4]}}
termination: {{max_steps: 20}}
algorithms:
  - {{kind: ppo, num_envs: 4, num_steps: 16, num_minibatches: 2, update_epochs: 1,
     actor: {{hidden: [8]}}, critic: {{hidden: [8]}}}}
curriculum:
  stages:
    - name: cur
      trials: 1
      budget: {{total_timesteps: 256}}
      eval_every: 128
      eval_episodes: 2
      select: {{metric: eval/episodic_return}}
      parameter_schedule:
        - {{path: {R}, low: 5, high: 5, until_episode: 4}}
        - {{path: {R}, low: 5, high: 10, until_episode: 10}}
        - {{path: {R}, low: 10, high: 15}}
evaluation:
  overrides: {{scenario.target.spawn.radius: [0, R]}}
  episodes: 2
  trajectories: 0
  scenarios:
    - {{name: fix12, overrides: {{{R}: 12.0}}}}
    - {{name: base}}
"""


def _write(tmp_path: Path, text: str = SPEC) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_a_path_that_cannot_be_drawn_per_episode_is_refused_at_its_line(tmp_path: Path) -> None:
    text = SPEC.replace(
        f"        - {{path: {R}, low: 10, high: 15}}",
        "        - {path: scenario.world.ceiling, low: 10, high: 15}",
    )
    with pytest.raises(SpecError) as error:
        load_plan(_write(tmp_path, text))
    [problem] = error.value.problems
    assert problem.key == "curriculum.stages.0.parameter_schedule.2.path"
    assert (
        problem.line
        == text.splitlines().index("        - {path: scenario.world.ceiling, low: 10, high: 15}")
        + 1
    )
    assert "stage 'cur'" in problem.message and "'scenario.world.ceiling'" in problem.message
    assert "scenario.parameters.<name>: scenario.parameters.R" in problem.message


def test_only_the_training_env_draws_the_schedule(tmp_path: Path) -> None:
    plan = load_plan(_write(tmp_path))
    [unit] = plan.units
    make_env, _ = env_factory(unit, None)
    training, evaluation = make_env(4, 0), make_env(2, 1)
    assert training.sim.schedule is not None and training.sim.schedule.paths == (R,)
    training.reset()
    assert np.all(training.sim.randomised()[R] == 5.0)  # the first segment: [5, 5]
    assert evaluation.sim.schedule is None
    evaluation.reset()
    assert evaluation.sim.randomised() == {}
    np.testing.assert_array_equal(evaluation.sim.randomiser.values[R], [6.0, 6.0])
    values = {s.name: s.spec.scenario.parameters["R"] for s in plan.scenarios}
    assert values == {"fix12": 12.0, "base": 6.0}
    assert f"{R} ~ schedule uniform[5, 5] until 4 episodes, uniform[5, 10] until 10 " in (
        describe_spec(plan.spec)
    )
    for scenario in plan.scenarios:  # the final test reads R for every spawn
        assert scenario.spec.scenario.target.spawn.radius == (0.0, "R")


def test_a_tiny_scheduled_study_runs(tmp_path: Path) -> None:
    out = tmp_path / "run"
    spec = _write(tmp_path)
    assert main(["run", str(spec), "--out", str(out), "--no-progress", "--no-report"]) == 0
    results = json.loads((out / "results.json").read_text())
    assert results["algorithms"]
    metrics = [
        json.loads(line)
        for path in sorted(out.rglob("metrics.jsonl"))
        for line in path.read_text().splitlines()
    ]
    segments = [m[f"charts/schedule/{R}"] for m in metrics if f"charts/schedule/{R}" in m]
    drawn = [m[f"randomised/{R}"] for m in metrics if f"randomised/{R}" in m]
    assert segments and drawn
    assert max(segments) > 0  # 256 steps of 4 envs of 20 steps: past the first 4 episodes
    assert all(5.0 <= d <= 15.0 for d in drawn)
    assert not any(k.startswith("eval/") and "schedule" in k for m in metrics for k in m)


def test_a_tiny_scheduled_game_study_runs(tmp_path: Path) -> None:
    from study_helpers import HERE

    from uavspec.study import run_study

    annulus = {"kind": "annulus", "height": [3, 6]}
    overrides = {
        "scenario.parameters": {"R": 8.0},
        "scenario.agents.0.spawn": {**annulus, "radius": ["R", "R"]},
        "scenario.agents.1.spawn": {**annulus, "radius": [0, "R"]},
        "termination.max_steps": 20,
        "algorithms.ppo_vs_sac.enabled": False,
        "curriculum.stages": [
            {
                "name": "cur",
                "trials": 1,
                "eval_every": 512,
                "eval_episodes": 2,
                "select": {"metric": "eval/pursuer/episodic_return", "mode": "max"},
                "sampler": {"kind": "random"},
                "pruner": {"kind": "none"},
                "parameter_schedule": [
                    {"path": R, "low": 5, "high": 5, "until_episode": 8},
                    {"path": R, "low": 5, "high": 10},
                ],
            }
        ],
        "evaluation.episodes": 2,
    }
    out = tmp_path / "run"
    run_study(HERE / "specs" / "tiny_game.yaml", out=out, overrides=overrides, progress=False,
              render=False)  # fmt: skip
    metrics = [
        json.loads(line)
        for path in sorted(out.rglob("metrics.jsonl"))
        for line in path.read_text().splitlines()
    ]
    segments = [m[f"charts/schedule/{R}"] for m in metrics if f"charts/schedule/{R}" in m]
    assert segments and segments[-1] == 1.0


def test_a_quick_run_divides_the_switch_points_like_the_budget() -> None:
    spec = Path(__file__).resolve().parents[2] / "specs" / "kallstrom2020" / "recon_cur1.yaml"
    full, quick = load_plan(spec), load_plan(spec, quick=True)
    steps = [s.until_step for s in full.units[0].stage.parameter_schedule]
    assert steps[:3] == [80_000, 160_000, 240_000] and steps[3] is None
    assert [s.until_step for s in quick.units[0].stage.parameter_schedule] == [
        8_000,
        16_000,
        24_000,
        None,
    ]
    assert quick.units[0].total_timesteps == full.units[0].total_timesteps // 10
