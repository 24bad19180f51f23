"""Compiled readings of the world-frame kinematic sensors (numba), one env at a time.

The numpy paths of :class:`~uavspec.sensors.position.Position`,
:class:`~uavspec.sensors.velocity_world.VelocityWorld` and the world frame of
:class:`~uavspec.sensors.relative.Relative`, operation by operation in their order (basic
arithmetic, square roots and clips only, all correctly rounded), so the readings are the numpy
paths' bit for bit; each reading is computed in float64 and rounded to float32 once at the
end. What a numpy call costs per sensor and step (a dozen array passes and temporaries) is one
call here.
"""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit(inline=True)
def _clip(x: float, low: float, high: float) -> float:
    """``np.clip`` of one float: a nan stays nan."""
    if x < low:
        return low
    if x > high:
        return high
    return x


@njit()
def position_reading(
    p: np.ndarray, lo: np.ndarray, span: np.ndarray, ground: float, ceiling: float, limit: float
) -> np.ndarray:
    """(N, 3) float32: ``2 (p_xy - lo) / span - 1`` and ``2 (z - ground) / ceiling - 1``,
    clipped to ``±limit`` (the box world of :class:`~uavspec.sensors.position.Position`)."""
    n = p.shape[0]
    out = np.empty((n, 3), dtype=np.float32)
    for i in range(n):
        for j in range(2):
            out[i, j] = np.float32(_clip(2.0 * (p[i, j] - lo[j]) / span[j] - 1.0, -limit, limit))
        out[i, 2] = np.float32(_clip(2.0 * (p[i, 2] - ground) / ceiling - 1.0, -limit, limit))
    return out


@njit()
def scaled_reading(v: np.ndarray, scale: float, limit: float) -> np.ndarray:
    """(N, 3) float32 ``clip(v / scale, -limit, limit)``."""
    n = v.shape[0]
    out = np.empty((n, 3), dtype=np.float32)
    for i in range(n):
        for j in range(3):
            out[i, j] = np.float32(_clip(v[i, j] / scale, -limit, limit))
    return out


@njit()
def relative_world_reading(
    p: np.ndarray,
    v: np.ndarray,
    p_other: np.ndarray,
    v_other: np.ndarray,
    quantities: np.ndarray,
    position_scale: float,
    velocity_scale: float,
    limit: float,
) -> np.ndarray:
    """(N, width) float32 world-frame relative reading, ``quantities`` in order (0: position,
    offset and distance, 4 columns; 1: velocity, 3 columns); see
    :class:`~uavspec.sensors.relative.Relative`."""
    n = p.shape[0]
    width = 0
    for q in quantities:
        width += 4 if q == 0 else 3
    out = np.empty((n, width), dtype=np.float32)
    for i in range(n):
        col = 0
        for q in quantities:
            if q == 0:
                d0 = (p_other[i, 0] - p[i, 0]) / position_scale
                d1 = (p_other[i, 1] - p[i, 1]) / position_scale
                d2 = (p_other[i, 2] - p[i, 2]) / position_scale
                distance = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
                if distance > 1.0:
                    distance = 1.0
                out[i, col] = np.float32(_clip(d0, -1.0, 1.0))
                out[i, col + 1] = np.float32(_clip(d1, -1.0, 1.0))
                out[i, col + 2] = np.float32(_clip(d2, -1.0, 1.0))
                out[i, col + 3] = np.float32(distance)
                col += 4
            else:
                for j in range(3):
                    u = (v_other[i, j] - v[i, j]) / velocity_scale
                    out[i, col + j] = np.float32(_clip(u, -limit, limit))
                col += 3
    return out
