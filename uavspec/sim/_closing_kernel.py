"""Compiled closing speed (numba) of :class:`uavspec.rewards.closing_speed.ClosingSpeed`, one
env at a time: both distances, their difference over the step length and the clip in one
pass. The arithmetic is the numpy reference's, term by term and in its order (the same numbers
to the last bit; a NaN stays NaN, as through ``np.clip``)."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit()
def closing_speed(
    own_before: np.ndarray,
    other_before: np.ndarray,
    own_after: np.ndarray,
    other_after: np.ndarray,
    step_length: float,
) -> np.ndarray:
    """(N,) ``clip((|p - q|_before - |p - q|_after) / step_length, -1, 1)`` of positions
    (N, 3) ``p`` (own) and ``q`` (other) before and after a step."""
    n = own_before.shape[0]
    out = np.empty(n)
    for i in range(n):
        d0 = own_before[i, 0] - other_before[i, 0]
        d1 = own_before[i, 1] - other_before[i, 1]
        d2 = own_before[i, 2] - other_before[i, 2]
        before = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        e0 = own_after[i, 0] - other_after[i, 0]
        e1 = own_after[i, 1] - other_after[i, 1]
        e2 = own_after[i, 2] - other_after[i, 2]
        after = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
        x = (before - after) / step_length
        if x < -1.0:
            x = -1.0
        elif x > 1.0:
            x = 1.0
        out[i] = x
    return out
