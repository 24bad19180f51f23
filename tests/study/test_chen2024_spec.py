"""The attacker/defender study's specs (specs/chen2024/): Table 1's conditions on hand-placed
drones, the 17 observations of Table 2, the reward terms of each design on a hand-computed
state, and the changed start."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from uavspec.envs.game import BatchedGame
from uavspec.sim.outcomes import Bodies, build_outcomes, first_outcome
from uavspec.spec.loader import load_spec

SPECS = Path(__file__).resolve().parents[2] / "specs" / "chen2024"
FLAG = np.array([10.0, 10.0, 10.0])


@pytest.fixture(scope="module")
def original():
    return load_spec(SPECS / "original.yaml")


def _decide(spec, defender, attacker, step=10):
    """The outcome name Table 1 gives for one end-of-step position of each drone."""
    outcomes = build_outcomes(list(spec.outcomes))
    bodies = Bodies(
        paths={"defender": np.array([[defender]] * 2, float), "attacker": np.array([[attacker]] * 2, float),
               "target": FLAG[None, None]},
        alive={"defender": np.ones(1, bool), "attacker": np.ones(1, bool), "target": np.ones(1, bool)},
        step=np.array([step]),
        ground=0.0,
        max_steps=spec.termination.max_steps,
    )  # fmt: skip
    code = int(first_outcome(outcomes, bodies)[0])
    return "running" if code == 0 else outcomes[code - 1].name


@pytest.mark.parametrize(
    ("defender", "attacker", "step", "expected"),
    [
        ((0, 0, 15), (20, 20, 15), 0, "running"),  # the start
        ((5.4, 5.4, 12.4), (5.0, 5.0, 12.0), 10, "intercepted"),  # 0.4 m on every axis
        ((5.6, 5.0, 12.0), (5.0, 5.0, 12.0), 10, "running"),  # 0.6 m on x: no capture
        ((0, 0, 15), (10.45, 9.55, 10.45), 10, "flag_captured"),  # 0.45 m per axis of the flag
        ((0, 0, 15), (10.45, 9.55, 10.55), 10, "running"),  # 0.55 m in height
        (
            (0, 0, 15),
            (10 + 41 / math.sqrt(2), 10 + 41 / math.sqrt(2), 10),
            10,
            "attacker_driven_off",
        ),
        ((0, 0, 15), (30, 30, 0.9), 10, "attacker_landed"),  # below 1 m
        ((0, 0, 0.9), (30, 30, 15), 10, "defender_landed"),
        ((0, 0, 15), (20, 20, 15), 100, "overtime"),  # 50 s
        # both hold: the defender's interception is tested first (the order of Table 1)
        ((10.2, 10.2, 10.2), (10.0, 10.0, 10.0), 10, "intercepted"),
    ],
)
def test_table_1_decides_hand_placed_drones(original, defender, attacker, step, expected) -> None:
    assert _decide(original, defender, attacker, step) == expected


def test_the_winners_of_table_1(original) -> None:
    winners = {o.name: o.winner for o in original.outcomes}
    assert winners == {
        "intercepted": "defenders", "flag_captured": "attackers",
        "attacker_driven_off": "defenders", "attacker_landed": "defenders",
        "defender_landed": "attackers", "overtime": "tie",
    }  # fmt: skip


def test_the_17_observations_of_table_2_at_the_start(original) -> None:
    game = BatchedGame(original, 1, seed=0)
    obs = game.reset()
    for agent in ("defender", "attacker"):
        assert obs[agent].shape == (1, 17)
    expected = [-2, -2, 0, 0, 0, 0,  # defender - attacker [10 m], velocity [1 m/s]
                1, 1, 0.5, 0, 0, 0,  # attacker - flag
                0, 0,  # end code, time / 50 s
                0, 0, 0]  # acceleration  # fmt: skip
    np.testing.assert_allclose(obs["attacker"][0], expected)
    np.testing.assert_allclose(obs["defender"][0], expected)


def _terms(spec, defender_velocity, attacker_velocity):
    """Each drone's reward terms after one decision from the start with constant commands."""
    game = BatchedGame(spec, 1, seed=0)
    game.reset()
    step = game.step({
        "defender": np.array([[*defender_velocity, 0.0]]),
        "attacker": np.array([[*attacker_velocity, 0.0]]),
    })  # fmt: skip
    bodies = game.frames[0].others
    terms = {a: {k: float(v[0]) for k, v in step.infos[a]["reward_terms"].items()}
             for a in game.agents}  # fmt: skip
    return terms, {a: bodies[a] for a in game.agents}


def test_the_original_terms_on_the_first_decision(original) -> None:
    terms, bodies = _terms(original, (1, 1, 0), (-1, -1, -1))
    d = bodies["attacker"].position[0] - bodies["defender"].position[0]
    f = FLAG - bodies["attacker"].position[0]
    inv = lambda x: math.exp(1 / max(abs(x), 0.5))  # noqa: E731
    defender, attacker = terms["defender"], terms["attacker"]
    # (24) and (27): exp(1/|P_DA|) - 1 per axis; -exp(1/|P_AT|) per axis
    assert defender["dis_DA"] == pytest.approx(sum(inv(x) - 1 for x in d))
    assert defender["dis_AT"] == pytest.approx(-sum(inv(x) for x in f))
    assert attacker["dis_AT"] == pytest.approx(sum(inv(x) - 1 for x in f))
    assert attacker["dis_DA"] == pytest.approx(-sum(inv(x) for x in d))
    # (28)-(31): the drones close on each other on x and y; the attacker descends towards the
    # flag, away from the defender (which holds 15 m): z opens between them
    assert attacker["vel_AT"] == 15.0  # +5 on each axis
    assert defender["vel_AT"] == -9.0  # the attacker closes on the flag: -3 on each axis
    assert d[2] < 0 and defender["vel_DA"] == 5.0  # +5 +5 -5
    assert attacker["vel_DA"] == -3.0  # -(+3 +3 -3): the defender closes on x and y
    assert attacker["end"] == 0.0 and defender["end"] == 0.0
    # (33): minus the time since the start [s]; (34): -0.1 sum |a|
    assert attacker["time"] == -0.5
    a = bodies["attacker"].acceleration[0]
    assert attacker["acc"] == pytest.approx(-0.1 * np.abs(a).sum())
    assert np.abs(a).sum() > 0


def test_the_redesigned_terms_are_linear_axis_distances() -> None:
    spec = load_spec(SPECS / "redesigned.yaml")
    terms, bodies = _terms(spec, (0, 0, 0), (0, 0, 0))
    d = bodies["attacker"].position[0] - bodies["defender"].position[0]
    f = FLAG - bodies["attacker"].position[0]
    assert terms["attacker"]["dis_AT"] == pytest.approx(-np.abs(f).sum())  # (37)
    assert terms["defender"]["dis_DA"] == pytest.approx(-np.abs(d).sum())  # (38)
    assert terms["attacker"]["dis_DA"] == pytest.approx(np.abs(d).sum())  # (39)
    assert terms["defender"]["dis_AT"] == pytest.approx(np.abs(f).sum())  # (40)
    # at rest: 40 m and 15 m of per-axis distance
    assert terms["attacker"]["dis_DA"] == pytest.approx(40.0)
    assert terms["attacker"]["dis_AT"] == pytest.approx(-25.0)


def test_the_changed_start_mirrors_the_attacker_and_the_flag() -> None:
    spec = load_spec(SPECS / "changed_start.yaml")
    game = BatchedGame(spec, 1, seed=0)
    obs = game.reset()
    where = game.positions()
    np.testing.assert_allclose(where["attacker"][0], [-20, 20, 15])
    np.testing.assert_allclose(game.frames[0].target[0], [-10, 10, 10])
    np.testing.assert_allclose(where["defender"][0], [0, 0, 15])
    # the same distances, x mirrored
    np.testing.assert_allclose(obs["attacker"][0][:9], [2, -2, 0, 0, 0, 0, -1, 1, 0.5])


@pytest.mark.parametrize(
    ("name", "second"), [("original.yaml", -0.5), ("ablation_elapsed_time.yaml", -1.0)]
)
def test_eq_33_in_its_two_readings(name: str, second: float) -> None:
    """The step's duration charged every step (the study), or the time since the start
    (the ablation): the same on the first decision, apart from the second on."""
    game = BatchedGame(load_spec(SPECS / name), 1, seed=0)
    game.reset()
    hold = {a: np.zeros((1, 4)) for a in game.agents}
    first = game.step(hold).infos["attacker"]["reward_terms"]["time"][0]
    later = game.step(hold).infos["attacker"]["reward_terms"]["time"][0]
    assert (first, later) == (-0.5, second)
