"""A preference theta between two objectives (Källström & Heintz 2020, Eq. 15): drawn per
episode, weighting ``theta * first + (1 - theta) * second + fixed others``, and observed."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError
from test_reward_terms import make_events, make_frame, make_scene

from uavspec.rewards._compose import RewardFunction, observed_objectives
from uavspec.sim.types import Transition
from uavspec.spec.task import Rewards

TERMS = [
    {"kind": "time_penalty", "name": "time", "objective": "time", "weight": 1.0},
    {"kind": "time_penalty", "name": "safe", "objective": "safe", "weight": 2.0},
    {"kind": "time_penalty", "name": "tgt", "objective": "tgt", "weight": 3.0},
]


def _rewards(low: float, high: float, observe: bool = True) -> Rewards:
    preference = {"first": "time", "second": "safe", "range": [low, high], "fixed": {"tgt": 1.0}}
    return Rewards.model_validate(
        {"terms": TERMS, "scalarisation": {"preference": preference, "observe": observe}}
    )


def _step(n: int) -> Transition:
    frame = make_frame([[0.0, 0.0, 5.0]] * n)
    return Transition(frame, frame, make_events(n), 0.1, 100)


def test_theta_weights_the_two_objectives_and_the_others_keep_theirs() -> None:
    rewards = RewardFunction(_rewards(0.2, 0.8), make_scene(), 64, np.random.default_rng(0))
    theta = rewards.observed_weights()[:, 0].astype(np.float64)
    assert np.all((theta >= 0.2) & (theta <= 0.8)) and theta.std() > 0.1
    out = rewards(_step(64))
    # time -1, safe -2, tgt -3: theta (-1) + (1 - theta) (-2) + (-3)
    np.testing.assert_allclose(out.reward, theta - 5.0, rtol=1e-6)
    assert observed_objectives(_rewards(0.2, 0.8)) == ["time"]


def test_theta_is_drawn_again_for_the_envs_that_reset_only() -> None:
    rewards = RewardFunction(_rewards(0.2, 0.8), make_scene(), 4, np.random.default_rng(1))
    before = rewards.observed_weights().copy()
    rewards.reset(np.array([True, False, True, False]))
    after = rewards.observed_weights()
    assert np.all(after[[1, 3]] == before[[1, 3]]) and np.all(after[[0, 2]] != before[[0, 2]])


def test_a_fixed_theta_evaluates_one_preference() -> None:
    rewards = RewardFunction(_rewards(0.5, 0.5, observe=False), make_scene(), 3,
                             np.random.default_rng(0))  # fmt: skip
    np.testing.assert_allclose(rewards(_step(3)).reward, [-4.5] * 3)
    assert (
        rewards.observed_weights() is None
        and observed_objectives(_rewards(0.5, 0.5, observe=False)) == []
    )


def test_a_preference_is_checked() -> None:
    with pytest.raises(ValidationError, match="within \\[0, 1\\]"):
        _rewards(0.5, 1.5)
    both = {"preference": {"first": "a", "second": "b", "range": [0, 1]}, "weights": {"a": 1}}
    with pytest.raises(ValidationError, match="exactly one of"):
        Rewards.model_validate({"terms": TERMS, "scalarisation": both})


def test_theta_reaches_the_observation_of_a_game() -> None:
    from pathlib import Path

    from uavspec.envs.game import BatchedGame
    from uavspec.spec.loader import load_spec

    pursuit = Path(__file__).resolve().parents[2] / "specs" / "pursuit_1v1.yaml"
    preference = {"first": "time", "second": "safe", "range": [0.2, 0.8], "fixed": {"tgt": 1.0}}
    rewards = {"terms": TERMS, "scalarisation": {"preference": preference}}
    plain = BatchedGame(load_spec(pursuit), 8, seed=0)
    game = BatchedGame(load_spec(pursuit, {"scenario.agents.0.rewards": rewards}), 8, seed=0)
    obs, base = game.reset(), plain.reset()
    assert obs["pursuer"].shape[1] == base["pursuer"].shape[1] + 1
    assert obs["evader"].shape == base["evader"].shape
    theta = obs["pursuer"][:, -1]
    assert np.all((theta >= 0.2) & (theta <= 0.8))
    step = game.step({a: np.zeros((8, 4)) for a in game.agents})
    np.testing.assert_allclose(step.reward["pursuer"], theta - 5.0, rtol=1e-6)
    assert game.spaces["pursuer"].observation_layout[-1][0].endswith("time")
