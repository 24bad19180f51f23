"""Wind: a constant mean plus Ornstein-Uhlenbeck gusts, independent per axis and per env.

Gust process (per axis, stationary std ``σ = gust_std``, correlation time ``τ = gust_tau``)::

    dg = -g / τ dt + σ sqrt(2 / τ) dW

sampled exactly on a grid of step ``dt``::

    g' = g e^{-dt/τ} + σ sqrt(1 - e^{-2 dt/τ}) ξ,   ξ ~ N(0, I)

so ``Var[g] = σ²`` at every step when ``g_0 ~ N(0, σ² I)``, and ``Corr[g_t, g_{t+s}] = e^{-s/τ}``.
The air velocity seen by drag is ``mean + g`` (world frame, m/s), the mean being the constant
wind plus ``speed`` towards ``direction_deg`` (0 = +x, counter-clockwise). With domain
randomisation the mean and ``σ`` are per env (:class:`WindParams`, drawn at each reset); every
function also takes the spec's :class:`~uavspec.spec.scenario.Wind` when it holds numbers only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uavspec.spec.distributions import is_random
from uavspec.spec.scenario import Wind


@dataclass(frozen=True)
class WindParams:
    """Per-env wind parameters: ``mean`` (N, 3) [m/s], ``gust_std`` (N,) [m/s], ``gust_tau`` [s].

    ``gusty`` says whether gusts are drawn at all (a random or non-zero ``gust_std``): it is
    fixed per spec, so the generator advances the same way whatever values are drawn.
    """

    mean: np.ndarray
    gust_std: np.ndarray
    gust_tau: float
    gusty: bool

    @staticmethod
    def from_values(
        config: Wind, speed: np.ndarray, direction_deg: np.ndarray, gust_std: np.ndarray
    ) -> WindParams:
        """The parameters of ``len(gust_std)`` envs from per-env ``speed`` [m/s] towards
        ``direction_deg`` [deg] and ``gust_std`` [m/s] (N,) each, on ``config.constant``."""
        n = gust_std.shape[0]
        mean = np.tile(np.asarray(config.constant, dtype=np.float64), (n, 1))
        if is_random(config.speed) or config.speed != 0.0:
            heading = np.deg2rad(direction_deg)
            mean[:, 0] += speed * np.cos(heading)
            mean[:, 1] += speed * np.sin(heading)
        gusty = is_random(config.gust_std) or config.gust_std != 0.0
        return WindParams(mean, gust_std, config.gust_tau, gusty)

    def take(self, rows: np.ndarray) -> WindParams:
        """The parameters of the envs ``rows`` (an int or bool index over N)."""
        return WindParams(self.mean[rows], self.gust_std[rows], self.gust_tau, self.gusty)

    @staticmethod
    def fixed(config: Wind, n: int) -> WindParams:
        """The parameters of ``n`` envs of a wind given by numbers only."""
        values = (config.speed, config.direction_deg, config.gust_std)
        if any(is_random(v) for v in values):
            raise ValueError("a randomised wind needs per-env values: use WindParams.from_values")
        speed, direction, std = (np.full(n, float(v)) for v in values)  # type: ignore[arg-type]
        return WindParams.from_values(config, speed, direction, std)


def _params(config: Wind | WindParams, n: int) -> WindParams:
    return config if isinstance(config, WindParams) else WindParams.fixed(config, n)


def wind_init(config: Wind | WindParams, n: int, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) initial gusts [m/s], drawn from the stationary distribution ``N(0, gust_std² I)``.

    Without gusts (``gust_std == 0``) the result is zeros and ``rng`` is not advanced.
    """
    p = _params(config, n)
    if not p.gusty:
        return np.zeros((n, 3))
    return p.gust_std[:, None] * rng.standard_normal((n, 3))


def wind_step(
    gust: np.ndarray, config: Wind | WindParams, dt: float, rng: np.random.Generator
) -> np.ndarray:
    """(N, 3) gusts [m/s] after ``dt`` s of the exact OU transition (see the module docstring).

    Without gusts (``gust_std == 0``) the gusts decay deterministically and ``rng`` is not
    advanced.
    """
    p = _params(config, gust.shape[0])
    decay = math.exp(-dt / p.gust_tau)
    if not p.gusty:
        return gust * decay
    spread = p.gust_std[:, None] * math.sqrt(-math.expm1(-2.0 * dt / p.gust_tau))
    return gust * decay + spread * rng.standard_normal(gust.shape)


def air_velocity(config: Wind | WindParams, gust: np.ndarray) -> np.ndarray:
    """(N, 3) air velocity [m/s] in the world frame: the mean wind plus the gusts."""
    return _params(config, gust.shape[0]).mean + gust


__all__ = ["WindParams", "air_velocity", "wind_init", "wind_step"]
