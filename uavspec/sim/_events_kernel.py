"""Compiled first-event search along each env's path (numba), one env at a time: the tests of
:func:`uavspec.sim.events.detect_events` written per segment, stopping at the first segment on
which any event holds. The arithmetic is the numpy reference's, term by term and in its order
(the distances agree to the last bit; a comparison can only differ on an exact tie)."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit()
def _target_hit(a: np.ndarray, b: np.ndarray, c: np.ndarray, radius: float) -> bool:
    """Whether segment ``a``-``b`` passes within ``radius`` of ``c`` (closest-point form of
    :func:`uavspec.sim.sweep.segment_point_distance`)."""
    d0, d1, d2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    dd = d0 * d0 + d1 * d1 + d2 * d2
    t = 0.0
    if dd > 0.0:
        t = ((c[0] - a[0]) * d0 + (c[1] - a[1]) * d1 + (c[2] - a[2]) * d2) / max(dd, 1e-300)
        t = min(max(t, 0.0), 1.0)
    e0 = a[0] + t * d0 - c[0]
    e1 = a[1] + t * d1 - c[1]
    e2 = a[2] + t * d2 - c[2]
    return math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) <= radius


@njit()
def first_events(
    path: np.ndarray,
    contact: np.ndarray,
    target: np.ndarray,
    target_radius: float,
    body_radius: float,
    ground: float,
    crash_ground: bool,
    out_of_bounds: bool,
    box_world: bool,
    world: np.ndarray,
) -> np.ndarray:
    """(4, N) bool: success, crash_ground, crash_obstacle, out_of_bounds on the first segment
    of each env's ``path`` (R + 1, N, 3) where any holds (all false if none does).

    ``contact`` (R, N) is the swept obstacle contact (false where obstacle crashes are off);
    ``world`` is ``(x0, x1, y0, y1, ceiling_z)`` for a box world, ``(cx, cy, radius,
    ceiling_z)`` for a cylinder."""
    segments, n = path.shape[0] - 1, path.shape[1]
    out = np.zeros((4, n), dtype=np.bool_)
    top = world[4] if box_world else world[3]
    for i in range(n):
        for k in range(segments):
            b = path[k + 1, i]
            hit = _target_hit(path[k, i], b, target[i], target_radius)
            low = crash_ground and b[2] - body_radius <= ground
            if box_world:
                left = b[0] < world[0] or b[0] > world[1] or b[1] < world[2] or b[1] > world[3]
            else:
                left = math.hypot(b[0] - world[0], b[1] - world[1]) > world[2]
            left = out_of_bounds and (left or b[2] > top)
            touched = contact[k, i]
            if hit or low or touched or left:
                out[0, i], out[1, i], out[2, i], out[3, i] = hit, low, touched, left
                break
    return out
