"""Known answers of the pure return, advantage and normalisation functions."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.algos.common.normalize import RewardNormalizer, RunningMeanStd
from uavspec.algos.common.returns import discounted_returns, explained_variance, gae, next_values
from uavspec.algos.common.schedules import scheduled_value


def test_gae_with_termination_and_truncation_by_hand() -> None:
    # env 0: terminated at t=1 (its final value 7 must be ignored), truncated at t=3 (bootstrap
    # from V(final_obs) = 10); env 1: no episode end, bootstrap from last_values = 4.
    rewards = np.array([[1, 1], [2, 1], [3, 1], [4, 1]], dtype=float)
    values = np.array([[0.5, 0], [1.0, 0], [1.5, 0], [2.0, 0]])
    terminated = np.array([[0, 0], [1, 0], [0, 0], [0, 0]], dtype=bool)
    dones = np.array([[0, 0], [1, 0], [0, 0], [1, 0]], dtype=bool)
    final_values = np.array([[0, 0], [7, 0], [0, 0], [10, 0]], dtype=float)
    last_values = np.array([99.0, 4.0])
    nv = next_values(values, last_values, final_values, dones)
    np.testing.assert_array_equal(nv, [[1.0, 0], [7, 0], [2.0, 0], [10, 4]])
    adv = gae(rewards, values, nv, terminated, dones, gamma=0.5, lam=0.5)
    # δ0 = 1 + .5*1 - .5 = 1; δ1 = 2 - 1 = 1; δ2 = 3 + .5*2 - 1.5 = 2.5; δ3 = 4 + .5*10 - 2 = 7
    # A3 = 7, A2 = 2.5 + .25*7, A1 = 1 (done), A0 = 1 + .25*1
    # env 1: δ = 1, 1, 1, 1 + .5*4 = 3; A3 = 3, A2 = 1.75, A1 = 1.4375, A0 = 1.359375
    expected = np.array([[1.25, 1.359375], [1.0, 1.4375], [4.25, 1.75], [7.0, 3.0]])
    np.testing.assert_allclose(adv, expected, rtol=0, atol=1e-12)


def test_gae_with_lambda_one_is_monte_carlo_minus_value() -> None:
    rng = np.random.default_rng(0)
    rewards, values = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
    dones = np.zeros((6, 3), dtype=bool)
    dones[2, 0] = dones[5] = True
    terminated = dones.copy()
    nv = next_values(values, np.zeros(3), np.zeros((6, 3)), dones)
    adv = gae(rewards, values, nv, terminated, dones, gamma=0.9, lam=1.0)
    np.testing.assert_allclose(adv + values, discounted_returns(rewards, dones, 0.9), atol=1e-12)


def test_discounted_returns_by_hand() -> None:
    rewards = np.array([[1.0], [2.0], [3.0], [4.0], [5.0]])
    dones = np.array([[0], [0], [1], [0], [0]], dtype=bool)
    expected = np.array([[1 + 0.5 * 2 + 0.25 * 3], [2 + 0.5 * 3], [3.0], [4 + 0.5 * 5], [5.0]])
    np.testing.assert_allclose(discounted_returns(rewards, dones, 0.5), expected, atol=1e-12)


def test_explained_variance() -> None:
    target = np.array([1.0, 2.0, 3.0, 4.0])
    assert explained_variance(target, target) == 1.0
    assert explained_variance(np.full(4, 2.5), target) == 0.0
    assert np.isnan(explained_variance(target, np.ones(4)))


def test_running_mean_std_matches_numpy_over_all_batches() -> None:
    rng = np.random.default_rng(1)
    batches = [rng.normal(3.0, 2.0, size=(n, 2)) for n in (5, 17, 1, 40)]
    rms = RunningMeanStd((2,), epsilon=0.0 + 1e-300)
    for b in batches:
        rms.update(b)
    data = np.concatenate(batches)
    np.testing.assert_allclose(rms.mean, data.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(rms.var, data.var(axis=0), rtol=1e-12)


def test_reward_normalizer_resets_the_discounted_return_at_episode_end() -> None:
    norm = RewardNormalizer(2, gamma=0.5, clip=100.0)
    norm(np.array([1.0, 1.0]), np.array([True, False]))
    np.testing.assert_array_equal(norm.discounted, [0.0, 1.0])
    norm(np.array([1.0, 1.0]), np.array([False, False]))
    np.testing.assert_array_equal(norm.discounted, [1.0, 1.5])


@pytest.mark.parametrize(
    ("schedule", "fraction", "expected"),
    [
        ("fixed", 0.7, 0.5),
        ("linear", 0.0, 0.5),
        ("linear", 0.5, 0.3),
        ("linear", 2.0, 0.1),
        ("exponential", 0.5, 0.5 * (0.2**0.5)),
        ("exponential", 1.0, 0.1),
    ],
)
def test_exploration_schedules(schedule: str, fraction: float, expected: float) -> None:
    value = scheduled_value(schedule, 0.5, 0.1, fraction)  # type: ignore[arg-type]
    assert value == pytest.approx(expected, abs=1e-12)
