"""The study sections of a spec: models, defaults, and located cross-field problems."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from uavspec.envs.stages import spec_for_stage, stage_list
from uavspec.errors import SpecError
from uavspec.spec.loader import load_spec, load_spec_data
from uavspec.spec.study import MAIN_STAGE, Budget, Stage

ROOT = Path(__file__).resolve().parents[2]
QUICKSTART = ROOT / "specs" / "quickstart.yaml"
SPECS = sorted((ROOT / "specs").rglob("*.yaml"))


def _write(tmp_path: Path, body: str, name: str = "study.yaml") -> Path:
    head = f"extends: {QUICKSTART}\nname: t\n"
    path = tmp_path / name
    path.write_text(head + textwrap.dedent(body))
    return path


def _problems(path: Path) -> list[tuple[str, int, str]]:
    with pytest.raises(SpecError) as info:
        load_spec(path)
    return [(p.key, p.line, p.message) for p in info.value.problems]


@pytest.mark.parametrize("path", SPECS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_shipped_spec_is_valid(path: Path) -> None:
    data = load_spec_data(path)[0]
    if "scenario" not in data:  # the fleet game's: a self-play study, or a bare game
        from uavspec.fleet.loader import load_fleet_game
        from uavspec.selfplay.spec import load_fleet_study

        load_fleet_study(path) if "self_play" in data else load_fleet_game(path)
        return
    game = "outcomes" in data or len(data["scenario"]["agents"]) > 1  # the multi-agent game's
    load_spec(path, several_agents=game)


def test_quickstart_is_a_two_stage_study() -> None:
    spec = load_spec(QUICKSTART)
    assert [s.name for s in stage_list(spec)] == ["near", "full"]
    assert [s.trials for s in stage_list(spec)] == [2, 2]
    near = spec_for_stage(spec, "near")
    assert near.actions.locked == ["yaw_rate"]
    assert near.scenario.target.spawn.radius == (4.0, 8.0)  # type: ignore[union-attr]
    assert spec_for_stage(spec, 1).scenario == spec.scenario
    assert spec.evaluation is not None and spec.evaluation.episodes == 100


def test_no_curriculum_is_one_main_stage(tmp_path: Path) -> None:
    spec = load_spec(_write(tmp_path, "curriculum: null\nevaluation: null\n"))
    assert stage_list(spec) == [MAIN_STAGE]
    assert MAIN_STAGE.trials == 1 and MAIN_STAGE.search == {}


def test_budget_per_algorithm_replaces_the_common_one() -> None:
    stage = Stage(
        name="s", budget=Budget(total_timesteps=10), budgets={"ppo": Budget(total_timesteps=5)}
    )
    assert stage.budget_for("ppo").total_timesteps == 5
    assert stage.budget_for("reinforce").total_timesteps == 10


def test_stage_problems_are_at_the_stage_lines(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              overrides:
                scenario.target.radius: -1
                algorithms.0.kind: sac
              budgets: {ppoo: {total_timesteps: 3}}
              search:
                ppo:
                  learning_rat: {kind: uniform, low: 1, high: 2}
                  num_steps: {kind: int, low: 0, high: 64}
            - name: a
              eval_episodes: 0
        """,
    )
    found = {(key, line) for key, line, _ in _problems(path)}
    assert found == {
        ("scenario.target.radius", 7),
        ("curriculum.stages.0.overrides.algorithms.0.kind", 8),
        ("curriculum.stages.0.budgets.ppoo", 9),
        ("curriculum.stages.0.search.ppo.learning_rat", 12),
        ("curriculum.stages.0.search.ppo.num_steps.low", 13),
        ("curriculum.stages.1.name", 14),
        ("curriculum.stages.1.select.metric", 14),
    }
    messages = " ".join(m for _, _, m in _problems(path))
    assert "did you mean 'learning_rate'?" in messages
    assert "did you mean 'ppo'?" in messages
    assert "num_steps: must be >= 1, got 0" in messages


def test_per_trial_values_need_one_value_per_trial(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              trials: 3
              search:
                ppo:
                  learning_rate: {kind: per_trial, values: [1.0e-4, 2.0e-4]}
                  gamma: {kind: per_trial, values: [0.9, 0.95, 1.5]}
        """,
    )
    found = {(key, line): message for key, line, message in _problems(path)}
    assert set(found) == {
        ("curriculum.stages.0.search.ppo.learning_rate.values", 9),
        ("curriculum.stages.0.search.ppo.gamma.values.2", 10),
    }
    assert (
        "2 values for trials=3" in found[("curriculum.stages.0.search.ppo.learning_rate.values", 9)]
    )


def test_stage_that_changes_the_observation_is_rejected(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
            - name: b
              overrides:
                sensors: [{kind: imu}]
        """,
    )
    found = {(key, line): message for key, line, message in _problems(path)}
    # the evaluation starts from the last stage, so it is wrong too (in the base file)
    lines = QUICKSTART.read_text().splitlines()
    evaluation_line = lines.index("  overrides:", lines.index("evaluation:")) + 1
    assert set(found) == {
        ("curriculum.stages.1.name", 6),
        ("evaluation.overrides", evaluation_line),
    }
    message = found[("curriculum.stages.1.name", 6)]
    assert "stage 'b' has 10 observations and 4 actions, stage 'a' 19 and 4" in message


def test_evaluation_spec_is_relative_to_the_file(tmp_path: Path) -> None:
    missing = _write(tmp_path, "evaluation: {spec: nothere.yaml}\n")
    [(key, line, message)] = _problems(missing)
    assert (key, line) == ("evaluation.spec", 3)
    assert f"looked for {tmp_path / 'nothere.yaml'}" in message
    (tmp_path / "other.yaml").write_text(
        f"extends: {QUICKSTART}\nname: other\noverrides:\n  scenario.target.radius: 2.5\n"
    )
    spec = load_spec(_write(tmp_path, "evaluation: {spec: other.yaml, episodes: 7}\n", "ok.yaml"))
    assert spec.evaluation is not None and spec.evaluation.episodes == 7


def test_parameter_schedule_is_validated(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              parameter_schedule:
                - {path: scenario.world.ceiling, low: -5, high: 3, until_episode: 10}
                - {path: scenario.world.ceiling, low: 9, high: 12, until_episode: 5}
                - {path: scenario.world.ceilin, low: 9, high: 12}
        """,
    )
    found = {(key, line) for key, line, _ in _problems(path)}
    assert found == {
        ("curriculum.stages.0.parameter_schedule.0.path", 7),
        ("curriculum.stages.0.parameter_schedule.1.until_episode", 8),
        ("curriculum.stages.0.parameter_schedule.2.path", 9),
    }


def test_select_slot_and_tie_breakers_are_checked_at_their_lines(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              trials: 2
              select:
                slot: 2
                tie_breakers: [{metric: returns/x, mode: max}]
        """,
    )
    found = {(key, line): message for key, line, message in _problems(path)}
    assert set(found) == {
        ("curriculum.stages.0.select.slot", 8),
        ("curriculum.stages.0.select.tie_breakers.0.metric", 9),
    }
    assert "select.slot must be < trials" in found[("curriculum.stages.0.select.slot", 8)]
    ok = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              trials: 2
              select:
                slot: 1
                tie_breakers: [{metric: charts/episodic_return, mode: max}]
        """,
        name="ok.yaml",
    )
    rule = stage_list(load_spec(ok))[0].select
    assert rule.slot == 1 and rule.tie_breakers[0].metric == "charts/episodic_return"


def test_outcome_metrics_name_their_episodes(tmp_path: Path) -> None:
    """Outcome fractions are eval/outcomes/* or charts/outcomes/*; the bare old name is
    refused with both."""
    old = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              select:
                tie_breakers: [{metric: outcomes/crash_obstacle, mode: min}]
        """,
    )
    [(key, _, message)] = _problems(old)
    assert key == "curriculum.stages.0.select.tie_breakers.0.metric"
    assert "eval/outcomes/crash_obstacle" in message
    assert "charts/outcomes/crash_obstacle" in message
    ok = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              select:
                tie_breakers: [{metric: eval/outcomes/crash_obstacle, mode: min}]
        """,
        name="ok.yaml",
    )
    breaker = stage_list(load_spec(ok))[0].select.tie_breakers[0]
    assert breaker.metric == "eval/outcomes/crash_obstacle"


def test_validate_warns_when_a_stage_sampler_or_pruner_cannot_act(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from uavspec.cli import main

    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: idle
              trials: 4
              search:
                ppo:
                  learning_rate: {kind: log_uniform, low: 1.0e-4, high: 1.0e-3}
            - name: active
              trials: 4
              sampler: {kind: tpe, n_startup_trials: 2}
              pruner: {kind: median, n_startup_trials: 1, n_warmup_steps: 100}
              search:
                ppo:
                  learning_rate: {kind: log_uniform, low: 1.0e-4, high: 1.0e-3}
            - name: replayed
              trials: 2
              pruner: {kind: none}
              search:
                ppo:
                  learning_rate: {kind: per_trial, values: [1.0e-4, 1.0e-3]}
            - name: late
              trials: 3
              budget: {total_timesteps: 500}
              sampler: {kind: random}
              pruner: {kind: median, n_startup_trials: 1, n_warmup_steps: 500}
        """,
    )
    assert main(["validate", str(path)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert [line.split(": ")[1] for line in err] == [
        "curriculum.stages.0.sampler",
        "curriculum.stages.0.pruner",
        "curriculum.stages.3.pruner",
    ]
    assert err[0].startswith(f"{path}:5:") and "n_startup_trials=10" in err[0]
    assert "random search" in err[0] and "never prunes" in err[1]
    assert "n_warmup_steps=500" in err[2]


def test_a_pinned_slot_per_algorithm_label(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        """\
        curriculum:
          stages:
            - name: a
              trials: 2
              select: {slot: {ppo: 1, reinforse: 0}}
            - name: b
              trials: 2
              select: {slot: {ppo: 2}}
        """,
    )
    found = {(key, line): message for key, line, message in _problems(path)}
    assert set(found) == {
        ("curriculum.stages.0.select.slot.reinforse", 7),
        ("curriculum.stages.1.select.slot.ppo", 10),
    }
    assert "did you mean 'reinforce'?" in found[("curriculum.stages.0.select.slot.reinforse", 7)]
    ok = _write(
        tmp_path,
        "curriculum: {stages: [{name: a, trials: 2, select: {slot: {ppo: 1}}}]}\n",
        name="ok.yaml",
    )
    rule = stage_list(load_spec(ok))[0].select
    assert rule.for_label("ppo").slot == 1 and rule.for_label("reinforce").slot is None
    from uavspec.study.plan import build_plan

    units = {u.label: u for u in build_plan(load_spec(ok)).units}
    assert units["ppo"].select.slot == 1 and units["reinforce"].select.slot is None


def test_a_disabled_algorithm_is_checked_but_not_planned() -> None:
    """``enabled: false`` keeps an entry (stages may still name it) out of the study."""
    from uavspec.study.plan import build_plan

    spec = load_spec("specs/sujecki2026/noise_dr.yaml")
    plan = build_plan(spec)
    assert plan.labels == ["ppo"]
    assert {u.label for u in plan.units} == {"ppo"}
    assert "enabled" not in next(u for u in plan.units).hyperparameters({})
    both = build_plan(load_spec("specs/sujecki2026/study.yaml"))
    assert both.labels == ["ppo", "reinforce"]
    with pytest.raises(SpecError, match=r"algorithms\.0\.enabled"):
        load_spec("specs/sujecki2026/study.yaml", {"algorithms.ppo.enabled": "sometimes"})
