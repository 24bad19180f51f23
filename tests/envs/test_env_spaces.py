"""Observation and action layouts come from the compiled spec: equal to the simulator's, and
the load-time checks of a study's stages build no simulator."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from uavspec.envs.core import BatchedSim
from uavspec.envs.spaces import agent_spaces
from uavspec.errors import SpecError
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
QUICKSTART = SPECS / "quickstart.yaml"
OBSERVED_WEIGHTS = {  # two objectives, their sampled weights appended to the observation
    "rewards.terms.4.objective": "speed",
    "rewards.scalarisation": {"sample": {"main": [0.2, 1.0], "speed": [0.0, 0.5]}},
}
CASES = {
    "quickstart": (QUICKSTART, None),
    "point_mass": (SPECS / "point_mass.yaml", None),
    "trees": (SPECS / "sujecki2026" / "trees.yaml", None),
    "noisy": (SPECS / "sujecki2026" / "noise_dr.yaml", None),
    "stacked": (SPECS / "point_mass.yaml", {"sensors.0.stack": 3}),
    "observed_weights": (QUICKSTART, OBSERVED_WEIGHTS),
}


@pytest.mark.parametrize("case", CASES)
def test_the_spaces_are_the_simulators(case: str) -> None:
    path, overrides = CASES[case]
    spec = load_spec(path, overrides)
    spaces = agent_spaces(spec)
    sim = BatchedSim(spec, 2, seed=0)
    assert spaces.observation_size == sim.observation_size == sim.reset().shape[1]
    assert list(spaces.observation_layout) == sim.observation_layout
    np.testing.assert_array_equal(spaces.observation_low, sim.observation_low)
    np.testing.assert_array_equal(spaces.observation_high, sim.observation_high)
    assert spaces.observation_low.dtype == np.float32
    assert spaces.action_names == sim.scene.action_names
    assert spaces.action_size == sim.action_size
    assert spaces.weights_size == sim.weights_size


def test_observed_weights_close_the_layout() -> None:
    spaces = agent_spaces(load_spec(QUICKSTART, OBSERVED_WEIGHTS))
    names = [name for name, _ in spaces.observation_layout[-2:]]
    assert names == ["objective_weight.main", "objective_weight.speed"]
    assert spaces.weights_size == 2
    assert spaces.observation_layout[-1][1] == slice(
        spaces.observation_size - 1, spaces.observation_size
    )


@pytest.fixture
def no_simulator(monkeypatch: pytest.MonkeyPatch) -> None:
    """Constructing a ``BatchedSim`` fails the test."""

    def refuse(self: BatchedSim, *args: object, **kwargs: object) -> None:
        raise AssertionError("a BatchedSim was built")

    monkeypatch.setattr(BatchedSim, "__init__", refuse)


@pytest.mark.usefixtures("no_simulator")
def test_validating_a_study_builds_no_simulator() -> None:
    spec = load_spec(QUICKSTART)  # two stages and an evaluation scenario: sizes compared
    assert isinstance(spec, Spec) and spec.curriculum is not None


@pytest.mark.usefixtures("no_simulator")
def test_a_stage_that_changes_the_spaces_is_still_rejected(tmp_path: Path) -> None:
    path = tmp_path / "study.yaml"
    path.write_text(
        f"extends: {QUICKSTART}\nname: t\n"
        + textwrap.dedent(
            """\
            curriculum:
              stages:
                - name: a
                - name: b
                  overrides:
                    sensors: [{kind: imu}]
            """
        )
    )
    with pytest.raises(SpecError) as info:
        load_spec(path)
    messages = [p.message for p in info.value.problems]
    expected = (
        "stage 'b' has 10 observations and 4 actions, stage 'a' 19 and 4: policies carry over "
        "only between equal spaces (lock action channels instead of removing them; keep the "
        "sensors)"
    )
    assert expected in messages
