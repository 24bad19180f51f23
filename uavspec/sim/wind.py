"""Wind: a constant mean plus Ornstein-Uhlenbeck gusts, independent per axis and per env.

Gust process (per axis, stationary std ``σ = gust_std``, correlation time ``τ = gust_tau``)::

    dg = -g / τ dt + σ sqrt(2 / τ) dW

sampled exactly on a grid of step ``dt``::

    g' = g e^{-dt/τ} + σ sqrt(1 - e^{-2 dt/τ}) ξ,   ξ ~ N(0, I)

so ``Var[g] = σ²`` at every step when ``g_0 ~ N(0, σ² I)``, and ``Corr[g_t, g_{t+s}] = e^{-s/τ}``.
The air velocity seen by drag is ``constant + g`` (world frame, m/s).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from uavspec.spec.scenario import Wind


def wind_init(config: Wind, n: int, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) initial gusts [m/s], drawn from the stationary distribution ``N(0, gust_std² I)``.

    With ``gust_std == 0`` the result is zeros and ``rng`` is not advanced.
    """
    if config.gust_std == 0.0:
        return np.zeros((n, 3))
    return config.gust_std * rng.standard_normal((n, 3))


def wind_step(gust: np.ndarray, config: Wind, dt: float, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) gusts [m/s] after ``dt`` s of the exact OU transition (see the module docstring).

    With ``gust_std == 0`` the gusts decay deterministically and ``rng`` is not advanced.
    """
    decay = math.exp(-dt / config.gust_tau)
    if config.gust_std == 0.0:
        return gust * decay
    spread = config.gust_std * math.sqrt(-math.expm1(-2.0 * dt / config.gust_tau))
    return gust * decay + spread * rng.standard_normal(gust.shape)


def air_velocity(config: Wind, gust: np.ndarray) -> np.ndarray:
    """(N, 3) air velocity [m/s] in the world frame: the constant wind plus the gusts."""
    return np.asarray(config.constant, dtype=np.float64) + gust


__all__ = ["air_velocity", "wind_init", "wind_step"]
