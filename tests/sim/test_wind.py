"""Wind: exact OU transition, stationary statistics, air velocity."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim.wind import air_velocity, wind_init, wind_step
from uavspec.spec.scenario import Wind


def test_calm_wind_is_deterministic_and_leaves_rng_alone() -> None:
    config = Wind(constant=(3.0, -1.0, 0.0))
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    gust = wind_init(config, 5, rng)
    np.testing.assert_array_equal(gust, np.zeros((5, 3)))
    np.testing.assert_array_equal(air_velocity(config, gust), np.tile([3.0, -1.0, 0.0], (5, 1)))
    decayed = wind_step(np.ones((5, 3)), config, 0.5, rng)
    np.testing.assert_allclose(decayed, np.full((5, 3), math.exp(-0.25)), rtol=1e-15)
    assert rng.bit_generator.state == before


def test_step_is_the_exact_ou_transition() -> None:
    config = Wind(gust_std=1.5, gust_tau=4.0)
    gust = np.array([[1.0, -2.0, 0.5], [0.0, 0.0, 0.0]])
    noise = np.random.default_rng(7).standard_normal((2, 3))
    expected = gust * math.exp(-0.1 / 4.0) + 1.5 * math.sqrt(1 - math.exp(-0.2 / 4.0)) * noise
    got = wind_step(gust, config, 0.1, np.random.default_rng(7))
    np.testing.assert_allclose(got, expected, rtol=1e-14)


def test_stationary_std_and_autocorrelation() -> None:
    config = Wind(constant=(2.0, 0.0, 0.0), gust_std=0.8, gust_tau=1.0)
    rng = np.random.default_rng(42)
    n, steps, dt = 20_000, 50, 0.02  # 50 steps of 0.02 s: lag 1 s = one tau
    g0 = wind_init(config, n, rng)
    g = g0
    for _ in range(steps):
        g = wind_step(g, config, dt, rng)
    # Stationary: std stays 0.8 on every axis (standard error ~0.4 % per axis here).
    np.testing.assert_allclose(g0.std(axis=0), np.full(3, 0.8), rtol=0.02)
    np.testing.assert_allclose(g.std(axis=0), np.full(3, 0.8), rtol=0.02)
    np.testing.assert_allclose(g.mean(axis=0), np.zeros(3), atol=0.02)
    # Corr[g_t, g_{t+1 s}] = exp(-1).
    corr = (g0 * g).mean(axis=0) / 0.8**2
    np.testing.assert_allclose(corr, np.full(3, math.exp(-1.0)), atol=0.02)
    air = air_velocity(config, g)
    np.testing.assert_allclose(air.mean(axis=0), [2.0, 0.0, 0.0], atol=0.02)


def test_seeded_sequences_repeat() -> None:
    config = Wind(gust_std=1.0, gust_tau=2.0)
    runs = []
    for _ in range(2):
        rng = np.random.default_rng(3)
        g = wind_init(config, 4, rng)
        for _ in range(10):
            g = wind_step(g, config, 0.1, rng)
        runs.append(g)
    np.testing.assert_array_equal(runs[0], runs[1])
