"""Reward composition: weights, names, objectives, scalarisation and per-episode resets."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from uavspec.rewards._compose import RewardFunction
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, Events, Frame, ObstacleArrays, SceneInfo, Transition
from uavspec.spec.task import Rewards

N = 3

SCENE = SceneInfo(
    world_shape="box",
    world_x=(-50.0, 50.0),
    world_y=(-50.0, 50.0),
    world_center=(0.0, 0.0),
    world_radius=50.0,
    ground=0.0,
    ceiling=40.0,
    target_radius=1.5,
    trigger_margin=1.0,
    collision_radius=0.25,
    action_names=("throttle", "roll", "pitch", "yaw"),
    control_period=0.1,
    max_steps=100,
)


def frame(x: list[float], yaw: list[float] | None = None) -> Frame:
    """Agents on the x axis, target at the origin, level, at rest, zero action."""
    n = len(x)
    position = np.zeros((n, 3))
    position[:, 0] = x
    return Frame(
        body=BodyState(
            position, np.zeros((n, 3)), quat_from_yaw(np.array(yaw or [0.0] * n)), np.zeros((n, 3))
        ),
        target=np.zeros((n, 3)),
        obstacles=ObstacleArrays.empty(n),
        action=np.zeros((n, 4)),
        step=np.full(n, 10, dtype=np.int64),
    )


def events(success: list[bool]) -> Events:
    n = len(success)
    off = np.zeros(n, dtype=bool)
    return Events(np.array(success), off, off, off, off, off)


def transition(
    before_x: list[float],
    after_x: list[float],
    success: list[bool] | None = None,
    yaw: tuple[list[float], list[float]] | None = None,
) -> Transition:
    ev = events(success or [False] * len(after_x))
    before = frame(before_x, yaw[0] if yaw else None)
    after = frame(after_x, yaw[1] if yaw else None)
    return Transition(before, after, ev, 0.1, 100)


def rewards(terms: list[dict[str, Any]], scalarisation: dict[str, Any] | None = None) -> Rewards:
    return Rewards.model_validate({"terms": terms, "scalarisation": scalarisation})


TERMS = [
    {"kind": "time_penalty", "weight": 0.5},
    {"kind": "approach_target", "name": "approach", "weight": 2.0, "objective": "progress"},
    {"kind": "distance", "weight": 3.0, "scale": 10.0, "objective": "progress"},
    {"kind": "target_reached", "weight": 100.0, "time_bonus": 0.0, "objective": "success"},
]
# before x = [10, 10, 10], after x = [5, 20, 10], success only for env 0
TIME = np.array([-0.5, -0.5, -0.5])
APPROACH = np.array([2.0, 0.0, 0.0])
DISTANCE = np.array([-1.5, -6.0, -3.0])
SUCCESS = np.array([100.0, 0.0, 0.0])


def step(fn: RewardFunction):
    return fn(transition([10, 10, 10], [5, 20, 10], success=[True, False, False]))


def test_weighted_sum_names_and_objectives() -> None:
    fn = RewardFunction(rewards(TERMS), SCENE, N, np.random.default_rng(0))
    assert fn.term_names == ["time_penalty", "approach", "distance", "target_reached"]
    assert fn.objective_names == ["main", "progress", "success"]
    out = step(fn)
    np.testing.assert_array_equal(out.terms["time_penalty"], TIME)
    np.testing.assert_array_equal(out.terms["approach"], APPROACH)
    np.testing.assert_allclose(out.terms["distance"], DISTANCE)
    np.testing.assert_array_equal(out.terms["target_reached"], SUCCESS)
    np.testing.assert_allclose(out.vector, np.stack([TIME, APPROACH + DISTANCE, SUCCESS], axis=1))
    np.testing.assert_allclose(out.reward, TIME + APPROACH + DISTANCE + SUCCESS)
    assert out.reward.dtype == np.float64
    assert fn.observed_weights() is None
    assert fn.weights() is None


def test_fixed_scalarisation() -> None:
    weights = {"main": 0.1, "progress": 0.6, "success": 0.3}
    fn = RewardFunction(rewards(TERMS, {"weights": weights}), SCENE, N, np.random.default_rng(0))
    out = step(fn)
    expected = 0.1 * TIME + 0.6 * (APPROACH + DISTANCE) + 0.3 * SUCCESS
    np.testing.assert_allclose(out.reward, expected)
    np.testing.assert_allclose(out.vector[:, 1], APPROACH + DISTANCE)
    np.testing.assert_allclose(fn.weights(), np.tile([0.1, 0.6, 0.3], (N, 1)))
    assert fn.observed_weights() is None  # fixed weights are not observed


SAMPLED_TERMS = [
    {"kind": "time_penalty", "objective": "time"},
    {"kind": "distance", "scale": 10.0, "objective": "progress"},
]
SAMPLE = {"time": (0.2, 0.8), "progress": (0.2, 0.8)}


def _expected_draws(seed: int, sizes: list[int]) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    lo, hi = np.array([0.2, 0.2]), np.array([0.8, 0.8])  # objectives sorted: progress, time
    out = []
    for m in sizes:
        theta = rng.uniform(lo, hi, size=(m, 2))
        out.append(theta / theta.sum(axis=1, keepdims=True))
    return out


def test_sampled_scalarisation_is_seeded_normalised_and_resampled_only_on_reset() -> None:
    fn = RewardFunction(
        rewards(SAMPLED_TERMS, {"sample": SAMPLE}), SCENE, N, np.random.default_rng(7)
    )
    assert fn.objective_names == ["progress", "time"]
    first, second = _expected_draws(7, [N, 2])
    w0 = fn.observed_weights()
    assert w0 is not None and w0.dtype == np.float32 and w0.shape == (N, 2)
    np.testing.assert_allclose(fn.weights(), first)
    np.testing.assert_allclose(fn.weights().sum(axis=1), np.ones(N))
    assert np.all((fn.weights() >= 0.2) & (fn.weights() <= 0.8))

    out = fn(transition([10, 10, 10], [5, 20, 10]))
    progress, time = np.array([-0.5, -2.0, -1.0]), -np.ones(N)
    np.testing.assert_allclose(out.reward, first[:, 0] * progress + first[:, 1] * time)

    mask = np.array([True, False, True])
    fn.reset(mask)
    now = fn.weights()
    np.testing.assert_array_equal(now[1], first[1])  # not reset: unchanged
    np.testing.assert_allclose(now[mask], second)  # reset: the next draws, in order
    assert not np.allclose(now[0], first[0])


def test_sampled_weights_unobserved() -> None:
    fn = RewardFunction(
        rewards(SAMPLED_TERMS, {"sample": SAMPLE, "observe": False}),
        SCENE,
        N,
        np.random.default_rng(7),
    )
    assert fn.observed_weights() is None
    np.testing.assert_allclose(fn.weights(), _expected_draws(7, [N])[0])


def test_reset_clears_stateful_terms_of_masked_envs_only() -> None:
    fn = RewardFunction(
        rewards([{"kind": "accumulated_rotation", "limit_rad": 1.0}]),
        SCENE,
        2,
        np.random.default_rng(0),
    )
    turn = transition([10, 10], [10, 10], yaw=([0.0, 0.0], [0.7, 0.7]))
    np.testing.assert_array_equal(fn(turn).reward, [0.0, 0.0])  # totals 0.7
    fn.reset(np.array([True, False]))
    np.testing.assert_array_equal(fn(turn).reward, [0.0, -1.0])  # totals 0.7, 1.4


def test_duplicate_names_are_rejected_at_build() -> None:
    # Spec files get the same check, with the offending line, from the spec loader.
    rewards([{"kind": "time_penalty"}, {"kind": "time_penalty", "name": "extra"}])
    spec = rewards([{"kind": "time_penalty"}, {"kind": "time_penalty"}])
    with pytest.raises(ValueError, match="unique"):
        RewardFunction(spec, SCENE, N, np.random.default_rng(0))


def test_scalarisation_objectives_must_match_the_terms() -> None:
    for weights in ({"time": 1.0}, {"time": 1.0, "progress": 1.0, "safety": 1.0}):
        spec = rewards(SAMPLED_TERMS, {"weights": weights})
        with pytest.raises(ValueError, match="objectives"):
            RewardFunction(spec, SCENE, N, np.random.default_rng(0))


def test_sample_ranges_must_allow_a_positive_weight() -> None:
    spec = rewards(SAMPLED_TERMS, {"sample": {"time": (0.0, 0.0), "progress": (0.0, 0.0)}})
    with pytest.raises(ValueError, match="positive weight"):
        RewardFunction(spec, SCENE, N, np.random.default_rng(0))
