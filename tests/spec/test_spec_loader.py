"""``load_spec``: resolution, validation messages, cross-field checks, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from uavspec.algos import ALGORITHM_CONFIGS
from uavspec.errors import Problem, SpecError
from uavspec.spec.loader import (
    apply_overrides_with_sources,
    load_spec,
    load_spec_data,
    load_spec_with_source,
    validate_data,
)

VALID = Path(__file__).parent / "valid"
TINY = (VALID / "tiny.yaml").read_text()


def _problems(tmp_path: Path, text: str, name: str = "s.yaml") -> list[str]:
    (tmp_path / name).write_text(text)
    with pytest.raises(SpecError) as caught:
        load_spec(tmp_path / name)
    prefix = f"{tmp_path}/"
    return [str(p).replace(prefix, "") for p in caught.value.problems]


def test_tiny_spec_loads() -> None:
    spec = load_spec(VALID / "tiny.yaml")
    assert (spec.name, spec.seed, spec.termination.max_steps) == ("tiny", 1, 100)
    assert spec.scenario.world.x == (-10.0, 10.0)
    assert spec.scenario.agents[0].dynamics.model_dump() == {
        **type(spec.scenario.agents[0].dynamics)().model_dump(),
        "mass": 1.0,
    }
    assert [s.kind for s in spec.sensors] == ["time_fraction"]  # type: ignore[attr-defined]


def test_child_spec_merges_its_base_and_applies_its_overrides() -> None:
    spec, source = load_spec_with_source(VALID / "child.yaml")
    assert spec.name == "child"
    assert (spec.scenario.world.x, spec.scenario.world.ceiling) == ((-10.0, 10.0), 20.0)
    assert spec.scenario.obstacles.count_range == (1, 3)
    assert [(s.name, s.stack) for s in spec.sensors] == [("clock", 1), ("clock2", 2)]
    assert spec.actions.locked == ["vz"]
    assert [t.weight for t in spec.rewards.terms] == [0.5]
    assert spec.termination.max_steps == 250
    assert spec.scenario.agents[0].dynamics.mass == 2.0  # type: ignore[attr-defined]
    assert source.files == (str(VALID / "child.yaml"), str(VALID / "tiny.yaml"))
    assert source.sources[("termination", "max_steps")].key.line == 16
    assert source.sources[("seed",)].key.file == str(VALID / "tiny.yaml")


def test_argument_overrides_apply_last() -> None:
    spec = load_spec(VALID / "child.yaml", {"termination.max_steps": 7, "seed": 4})
    assert (spec.termination.max_steps, spec.seed) == (7, 4)


def test_data_then_curriculum_style_overrides_then_validate() -> None:
    data, sources = load_spec_data(VALID / "tiny.yaml")
    data, sources = apply_overrides_with_sources(
        data, sources, {"scenario.target.radius": -1}, origin="stage"
    )
    with pytest.raises(SpecError) as caught:
        validate_data(data, sources)
    assert caught.value.problems == [
        Problem("stage", 1, 0, "scenario.target.radius", "must be > 0, got -1")
    ]


def test_every_problem_is_reported_sorted_by_line(tmp_path: Path) -> None:
    text = (
        TINY.replace("seed: 1", "seed: -1")
        .replace("mass: 1.0}", "mass: 1.0, drag: x}")
        .replace("max_steps: 100", "max_steps: 100, maxsteps: 3")
    )
    assert _problems(tmp_path, text) == [
        "s.yaml:2:7: seed: must be >= 0, got -1",
        "s.yaml:8:53: scenario.agents.0.dynamics.drag: expected a number, got 'x'",
        "s.yaml:16:31: termination.maxsteps: unknown key 'maxsteps'; did you mean 'max_steps'?",
    ]


def test_plain_union_errors_merge_or_keep_the_branch_that_got_furthest(tmp_path: Path) -> None:
    text = TINY.replace("scenario:\n", "scenario:\n  obstacles: {count: abc}\n")
    assert _problems(tmp_path, text) == [
        "s.yaml:4:22: scenario.obstacles.count: expected an integer or a list, got 'abc'"
    ]
    text = TINY.replace("scenario:\n", "scenario:\n  obstacles: {count: [1, x]}\n")
    assert _problems(tmp_path, text) == [
        "s.yaml:4:26: scenario.obstacles.count.1: expected an integer, got 'x'"
    ]


def test_unknown_key_without_a_close_match_lists_the_allowed_keys(tmp_path: Path) -> None:
    text = TINY.replace("termination: {max_steps: 100}", "termination: {zzz: 1}")
    assert _problems(tmp_path, text) == [
        "s.yaml:16:15: termination.zzz: unknown key 'zzz' (allowed: max_steps, crash_ground,"
        " crash_obstacle, out_of_bounds, elimination, target_success)"
    ]


def test_agent_sensor_names_and_multi_agent_locked_channels(tmp_path: Path) -> None:
    agents = """\
  agents:
    - name: a
      dynamics: {kind: point_mass, control: velocity}
      spawn: {kind: fixed, position: [0, 0, 2]}
      sensors: [{kind: time_fraction, name: t}, {kind: time_fraction, name: t}]
    - name: b
      dynamics: {kind: point_mass, control: acceleration}
      spawn: {kind: fixed, position: [1, 0, 2]}
"""
    text = TINY.replace(TINY[TINY.index("  agents:") : TINY.index("sensors:")], agents)
    text += "actions: {locked: [vx]}\n"
    assert _problems(tmp_path, text) == [
        "s.yaml:10:71: scenario.agents.0.sensors.1.name: duplicate sensor name 't'"
        " (also at line 10); give each sensor a unique 'name'",
        "s.yaml:11:7: scenario.agents.1: several agents are not supported yet: the env"
        " simulates one, but got 2 ('a', 'b')",
        "s.yaml:21:20: actions.locked.0: unknown action channel 'vx'"
        " (agent 'b' has: ax, ay, az, yaw_rate)",
    ]


def test_positions_in_a_cylinder_world(tmp_path: Path) -> None:
    text = TINY.replace(
        "{shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}",
        "{shape: cylinder, radius: 6, ceiling: 10}",
    ).replace("position: [0, 0, 2]}", "position: [5, 5, 2]}")
    assert _problems(tmp_path, text) == [
        "s.yaml:9:38: scenario.agents.0.spawn.position: position [5.0, 5.0, 2.0] is outside"
        " the world (within 6 m of (0, 0), z in [0, 10])"
    ]


@pytest.mark.skipif("ppo" not in ALGORITHM_CONFIGS, reason="no ppo config registered")
def test_algorithm_hyperparameters_are_checked_by_their_config(tmp_path: Path) -> None:
    text = TINY + "algorithms:\n  - kind: ppo\n    learning_rate: 0\n    gae_lambda: 2\n"
    assert _problems(tmp_path, text) == [
        "s.yaml:19:20: algorithms.0.learning_rate: must be > 0, got 0",
        "s.yaml:20:17: algorithms.0.gae_lambda: must be <= 1, got 2",
    ]
    ok = TINY + "algorithms:\n  - {kind: ppo, learning_rate: 0.001}\n  - {kind: ppo, name: b}\n"
    (tmp_path / "ok.yaml").write_text(ok)
    assert [a.label for a in load_spec(tmp_path / "ok.yaml").algorithms] == ["ppo", "b"]


@pytest.mark.parametrize(
    "text",
    [
        "1: 2\n",
        "name: x\nsensors: null\nscenario: []\nrewards: {terms: [5]}\n",
        TINY.replace("agents:", "agents: 3\n  x:"),
        TINY.replace("- kind: time_fraction", "- [time_fraction]"),
        TINY.replace("position: [5, 0, 2]", "position: {x: 1}"),
        TINY.replace("position: [5, 0, 2]", "position: [.nan, 0, 2]"),
        TINY.replace("ceiling: 10", "ceiling: 10, x: [1]"),
        TINY + "overrides: {sensors.0: 5}\n",
        TINY + "overrides: {name.x.y: 5}\n",
        TINY + "algorithms: [{name: x}]\n",
        TINY + "curriculum: 5\n",
    ],
)
def test_odd_input_is_a_spec_error_not_a_crash(tmp_path: Path, text: str) -> None:
    (tmp_path / "s.yaml").write_text(text)
    with pytest.raises(SpecError) as caught:
        load_spec(tmp_path / "s.yaml")
    assert caught.value.problems
    assert all(p.file == str(tmp_path / "s.yaml") and p.line > 0 for p in caught.value.problems)


def test_empty_extends_and_overrides_are_allowed(tmp_path: Path) -> None:
    (tmp_path / "s.yaml").write_text(TINY + "overrides: null\nextends: []\n")
    assert load_spec(tmp_path / "s.yaml") == load_spec(VALID / "tiny.yaml")


def test_reward_name_and_objective_checks_locate_the_term(tmp_path: Path) -> None:
    """The loader's own checks (the Rewards model may reject these first, less precisely)."""
    from uavspec.spec._checks import scalarisation_objectives, unique_names
    from uavspec.spec.task import Rewards, Scalarisation

    text = TINY.replace(
        "    - kind: time_penalty\n      weight: 0.01\n",
        "    - {kind: time_penalty, objective: speed}\n    - {kind: time_penalty}\n"
        "  scalarisation: {weights: {sped: 1.0}}\n",
    )
    (tmp_path / "s.yaml").write_text(text)
    data, sources = load_spec_data(tmp_path / "s.yaml")
    spec = load_spec(VALID / "tiny.yaml")
    term_type = type(spec.rewards.terms[0])
    terms = [term_type.model_validate(d) for d in data["rewards"]["terms"]]
    rewards = Rewards.model_construct(
        terms=terms, scalarisation=Scalarisation(weights={"sped": 1.0})
    )
    spec = spec.model_copy(update={"rewards": rewards})
    found = unique_names(spec, data, sources) + scalarisation_objectives(spec, data, sources)
    assert [str(p).replace(f"{tmp_path}/", "") for p in found] == [
        "s.yaml:15:8: rewards.terms.1.kind: duplicate reward term name 'time_penalty'"
        " (also at line 14); give each reward term a unique 'name'",
        "s.yaml:14:39: rewards.terms.0.objective: objective 'speed' is not in"
        " scalarisation.weights; did you mean 'sped'? (objectives: sped)",
        "s.yaml:15:7: rewards.terms.1: objective 'main' is not in scalarisation.weights"
        " (objectives: sped)",
        "s.yaml:16:29: rewards.scalarisation.weights.sped: objective 'sped' has no reward term"
        " (set 'objective: sped')",
    ]
