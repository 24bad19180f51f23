"""Compiled first-event search along each env's path (numba), one env at a time: the tests of
:func:`uavspec.sim.events.detect_events` written per segment, stopping at the first segment on
which any event holds. The arithmetic is the numpy reference's, term by term and in its order
(the distances agree to the last bit; a comparison can only differ on an exact tie). Every
coordinate is loaded as a scalar (no array views in the loop)."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit()
def _target_hit(
    a0: float,
    a1: float,
    a2: float,
    b0: float,
    b1: float,
    b2: float,
    c0: float,
    c1: float,
    c2: float,
    radius: float,
) -> bool:
    """Whether segment ``a``-``b`` passes within ``radius`` of ``c`` (closest-point form of
    :func:`uavspec.sim.sweep.segment_point_distance`)."""
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    dd = d0 * d0 + d1 * d1 + d2 * d2
    t = 0.0
    if dd > 0.0:
        t = ((c0 - a0) * d0 + (c1 - a1) * d1 + (c2 - a2) * d2) / max(dd, 1e-300)
        t = min(max(t, 0.0), 1.0)
    e0 = a0 + t * d0 - c0
    e1 = a1 + t * d1 - c1
    e2 = a2 + t * d2 - c2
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
    w0, w1, w2, w3 = world[0], world[1], world[2], world[3]
    top = world[4] if box_world else w3
    for i in range(n):
        c0, c1, c2 = target[i, 0], target[i, 1], target[i, 2]
        a0, a1, a2 = path[0, i, 0], path[0, i, 1], path[0, i, 2]
        for k in range(segments):
            b0, b1, b2 = path[k + 1, i, 0], path[k + 1, i, 1], path[k + 1, i, 2]
            hit = _target_hit(a0, a1, a2, b0, b1, b2, c0, c1, c2, target_radius)
            low = crash_ground and b2 - body_radius <= ground
            if box_world:
                left = b0 < w0 or b0 > w1 or b1 < w2 or b1 > w3
            else:
                left = math.hypot(b0 - w0, b1 - w1) > w2
            left = out_of_bounds and (left or b2 > top)
            touched = contact[k, i]
            if hit or low or touched or left:
                out[0, i], out[1, i], out[2, i], out[3, i] = hit, low, touched, left
                break
            a0, a1, a2 = b0, b1, b2
    return out
