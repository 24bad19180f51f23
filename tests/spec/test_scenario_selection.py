"""The same --set on validate, evaluate and render gives the same world (compared after a
reset of the env each command builds, not as text); render draws evaluate's episode."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, VectorEnv
from PIL import Image

import uavspec.envs.factory as factory
import uavspec.envs.summary as summary
import uavspec.study.scenarios as scenarios
from uavspec.algos import train
from uavspec.cli import main
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

SPEC = """\
name: pick
seed: 3
scenario:
  world: {shape: box, x: [-12, 12], y: [-12, 12], ceiling: 10}
  obstacles: {count: [1, 3], radius: [0.3, 0.5], height: [3, 6], min_spacing: 1.0, keep_out: 1.5}
  target: {spawn: {kind: uniform_box, low: [3, -4, 2], high: [6, 4, 3]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 3.0}
      spawn: {kind: uniform_box, low: [-2, -2, 2], high: [0, 2, 3]}
sensors:
  - {kind: target_relative}
  - {kind: time_fraction}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
termination: {max_steps: 12}
algorithms:
  - {kind: ppo, num_envs: 2, num_steps: 32, num_minibatches: 2, update_epochs: 1,
     total_timesteps: 64, actor: {hidden: [8]}, critic: {hidden: [8]}}
curriculum:
  stages:
    - {name: easy, overrides: {scenario.obstacles.count: 1}}
    - {name: hard, overrides: {scenario.obstacles.count: 4, scenario.obstacles.radius: [0.8, 0.9]}}
evaluation:
  episodes: 8
  scenarios:
    - {name: dense, layouts: 2, overrides: {scenario.obstacles.count: 6}}
"""
SET = ["--set", "scenario.obstacles.count=9", "--set", "scenario.target.radius=0.7"]


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """(spec file, checkpoint of a PPO policy trained for 64 steps on it)."""
    root = tmp_path_factory.mktemp("selection")
    spec_file = root / "pick.yaml"
    spec_file.write_text(SPEC)
    spec = load_spec(spec_file)

    def make_env(num_envs: int, seed: int) -> VectorEnv:
        mode = AutoresetMode.SAME_STEP
        return factory.make_vec_env(spec, num_envs, seed=seed, autoreset_mode=mode)

    return spec_file, train(spec.algorithms[0], make_env, seed=0, logdir=root / "run").checkpoint


def world(spec: Spec, seed: int) -> list[np.ndarray]:
    """Obstacles, target and start of a reset env of ``spec``: what a command would show."""
    env = factory.make_vec_env(spec, 1, seed=seed)
    env.reset()
    sim, o = env.sim, env.sim.obstacles
    return [
        o.cylinders[0][o.cylinder_mask[0]],
        sim.target[0],
        sim.dynamics.body(sim.state).position[0],
        np.array([spec.scenario.target.radius]),
    ]


def same(a: list[np.ndarray], b: list[np.ndarray]) -> bool:
    return all(x.shape == y.shape and np.array_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.fixture
def built(monkeypatch: pytest.MonkeyPatch) -> list[tuple[Spec, int]]:
    """Every (spec, seed) a command builds its env from (or validate summarises)."""
    calls: list[tuple[Spec, int]] = []
    real = factory.make_vec_env

    def capture(spec: Any, num_envs: int, *, seed: int | None = None, **kw: Any) -> Any:
        calls.append((spec, seed))
        return real(spec, num_envs, seed=seed, **kw)

    real_describe = summary.describe_spec

    def describe(spec: Spec, **kw: Any) -> str:
        calls.append((spec, spec.seed))
        return real_describe(spec, **kw)

    monkeypatch.setattr(factory, "make_vec_env", capture)
    monkeypatch.setattr(scenarios, "make_vec_env", capture)
    monkeypatch.setattr(summary, "describe_spec", describe)
    return calls


def test_validate_evaluate_and_render_build_the_same_world(
    study: tuple[Path, Path], built: list[tuple[Spec, int]], tmp_path: Path
) -> None:
    spec_file, checkpoint = study
    spec, ckpt, out = str(spec_file), str(checkpoint), str(tmp_path / "r.png")
    assert main(["validate", spec, *SET]) == 0
    assert main(["evaluate", ckpt, spec, *SET, "--episodes", "2", "--seed", "5"]) == 0
    assert main(["render", spec, *SET, "--seed", "5", "--out", out]) == 0
    (validated, _), (evaluated, e_seed), (rendered, r_seed) = built
    assert e_seed == r_seed == 5
    worlds = [world(s, 5) for s in (validated, evaluated, rendered)]
    assert len(worlds[0][0]) == 9  # --set wins over the spec's [1, 3]
    assert same(worlds[0], worlds[1]) and same(worlds[1], worlds[2])


def test_set_applies_after_a_stage_on_evaluate_and_render(
    study: tuple[Path, Path], built: list[tuple[Spec, int]], tmp_path: Path
) -> None:
    spec_file, checkpoint = study
    spec, ckpt, out = str(spec_file), str(checkpoint), str(tmp_path / "r.png")
    stage = ["--stage", "hard", *SET]
    assert main(["evaluate", ckpt, spec, *stage, "--episodes", "2"]) == 0
    assert main(["render", spec, *stage, "--out", out]) == 0
    (evaluated, seed), (rendered, _) = built
    a, b = world(evaluated, seed), world(rendered, seed)
    assert same(a, b)
    assert len(a[0]) == 9 and (a[0][:, 2] >= 0.8).all()  # --set count, the stage's radius
    assert main(["render", spec, "--stage", "hard", "--out", out]) == 0
    assert len(world(built[-1][0], seed)[0]) == 4  # without --set: the stage's own count


def test_render_of_a_scenario_episode_is_evaluates(
    study: tuple[Path, Path], built: list[tuple[Spec, int]], tmp_path: Path
) -> None:
    """Episode 5 of `dense` (2 layouts x 4) lies in its second layout's batch."""
    spec_file, checkpoint = study
    spec, ckpt, gif = str(spec_file), str(checkpoint), tmp_path / "e5.gif"
    assert main(["evaluate", ckpt, spec, "--scenario", "dense", *SET]) == 0
    assert len(built) == 2  # one batch per layout
    args = ["--scenario", "dense", "--episode", "5", "--policy", ckpt, "--out", str(gif)]
    assert main(["render", spec, *args, *SET]) == 0
    rendered, seed = built[-1]
    assert seed == built[1][1] and rendered == built[1][0]  # the same layout batch
    assert len(world(rendered, seed)[0]) == 9
    with Image.open(gif) as image:
        assert image.n_frames >= 2
    assert main(["render", spec, "--scenario", "dense", "--episode", "8", "--out", str(gif)]) == 2


def test_validate_describes_the_world_stages_and_scenarios(
    study: tuple[Path, Path], capsys: pytest.CaptureFixture
) -> None:
    spec_file, _ = study
    assert main(["validate", str(spec_file)]) == 0
    text = capsys.readouterr().out
    for line in (
        "world: box x -12 to 12 m, y -12 to 12 m (24 x 24 m), ground at 0 m, ceiling 10 m",
        "random trees: 1-3, radius 0.3-0.5 m, height 3-6 m, in the whole world; at least 1 m "
        "apart, none within 1.5 m of the start or target; a new random layout every episode",
        "start of 'uav': uniform in the box (-2, -2, 2) to (0, 2, 3) m, heading 0 deg",
        "target: uniform in the box (3, -4, 2) to (6, 4, 3) m; reached within 1 m",
        "wind: none",
        "stage 'easy', against the spec:\n    obstacles.count: 1-3 -> 1\n",
        "stage 'hard', against the spec:\n    obstacles.count: 1-3 -> 4\n"
        "    obstacles.radius: 0.3-0.5 -> 0.8-0.9\n",
        "scenario 'dense' (8 episodes, 2 fixed layouts of 4 episodes, final set, seed 4), "
        "against the last stage:\n    obstacles.count: 4 -> 6\n",
    ):
        assert line in text
    assert main(["validate", str(spec_file), *SET]) == 0
    text = capsys.readouterr().out
    assert "random trees: 9," in text
    assert "stage 'easy': as the spec" in text  # --set applies last: the stage's 1 is gone
    assert "target.radius" not in text and "obstacles.count" not in text
