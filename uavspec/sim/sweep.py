"""Swept contact tests: what a body of radius ``r`` touched while it flew a path.

A decision step spans ``action_repeat`` physics steps, and at the speeds policies fly a UAV can
move more than a trunk's diameter between decisions. Events are therefore decided on the path:
the positions at the start and after every physics step, joined by straight segments (each
physics step's chord; the curvature within one step of 0.02 s is far below a centimetre). A
segment touches a solid when its smallest signed distance to it is at most ``r``.

The signed distance to a convex solid (sphere, box turned about the vertical, capped vertical
cylinder) is a convex function of the point, so along a segment ``p(t) = a + t (b - a)`` it is
convex in ``t``:
spheres and the target have the closed form of the closest point, boxes and cylinders are
minimised by :data:`GOLDEN_ITERATIONS` golden-section steps (the bracket shrinks to 1e-10 of the
segment) after a cull that only skips sure misses. The numba kernel
(:mod:`uavspec.sim._sweep_kernel`) runs the same tests env by env; both give the same contacts.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from uavspec.sim import _jit, _sweep_kernel
from uavspec.sim.types import ObstacleArrays, box_footprint, box_frame, oriented_boxes

GOLDEN_ITERATIONS = 48
"""Golden-section steps per candidate segment and solid (bracket 0.618^48 ≈ 1e-10)."""

_INV_PHI = 0.6180339887498949  # 1 / golden ratio


def segment_point_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Distance [m] from points ``c`` to segments ``a``-``b`` (all (..., 3), broadcast)."""
    d = b - a
    dd = np.sum(d * d, axis=-1)
    t = np.clip(np.sum((c - a) * d, axis=-1) / np.maximum(dd, 1e-300), 0.0, 1.0)
    t = np.where(dd > 0.0, t, 0.0)
    return np.linalg.norm(a + t[..., None] * d - c, axis=-1)


def _cylinder_sdf(p: np.ndarray, cyl: np.ndarray, ground: float) -> np.ndarray:
    """Signed distance of points (..., 3) to capped cylinders (..., 4) on ``z = ground``."""
    half = 0.5 * cyl[..., 3]
    qr = np.sqrt((p[..., 0] - cyl[..., 0]) ** 2 + (p[..., 1] - cyl[..., 1]) ** 2) - cyl[..., 2]
    qz = np.abs(p[..., 2] - ground - half) - half
    outside = np.sqrt(np.maximum(qr, 0.0) ** 2 + np.maximum(qz, 0.0) ** 2)
    return outside + np.minimum(np.maximum(qr, qz), 0.0)


def _box_sdf(p: np.ndarray, box: np.ndarray) -> np.ndarray:
    """Signed distance of points (..., 3) to boxes (..., 8) = (centre, half, cos yaw, sin yaw),
    in the box's frame (:func:`~uavspec.sim.types.box_frame`)."""
    e = p - box[..., 0:3]
    x, y = box_frame(e[..., 0], e[..., 1], box)
    q = np.abs(np.stack([x, y, e[..., 2]], axis=-1)) - box[..., 3:6]
    outside = np.sqrt(np.sum(np.maximum(q, 0.0) ** 2, axis=-1))
    return outside + np.minimum(q.max(axis=-1), 0.0)


def _segment_min(
    a: np.ndarray, b: np.ndarray, sdf: Callable[[np.ndarray], np.ndarray]
) -> np.ndarray:
    """Smallest value of the convex ``sdf`` along segments ``a``-``b`` (K, 3): golden-section
    search on ``t``, then the smallest of the bracket's ends and the segment's ends."""
    d = b - a
    lo, hi = np.zeros(a.shape[0]), np.ones(a.shape[0])
    for _ in range(GOLDEN_ITERATIONS):
        t1 = hi - _INV_PHI * (hi - lo)
        t2 = lo + _INV_PHI * (hi - lo)
        f1 = sdf(a + t1[:, None] * d)
        f2 = sdf(a + t2[:, None] * d)
        left = f1 <= f2
        hi = np.where(left, t2, hi)
        lo = np.where(left, lo, t1)
    best = np.minimum(sdf(a), sdf(b))
    best = np.minimum(best, sdf(a + lo[:, None] * d))
    return np.minimum(best, sdf(a + hi[:, None] * d))


def _horizontal_gap(a: np.ndarray, b: np.ndarray, cx: np.ndarray, cy: np.ndarray) -> np.ndarray:
    """Horizontal distance [m] from vertical axes ``(cx, cy)`` to segments ``a``-``b``."""
    dx, dy = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    dd = dx * dx + dy * dy
    t = ((cx - a[..., 0]) * dx + (cy - a[..., 1]) * dy) / np.maximum(dd, 1e-300)
    t = np.where(dd > 0.0, np.clip(t, 0.0, 1.0), 0.0)
    return np.sqrt((a[..., 0] + t * dx - cx) ** 2 + (a[..., 1] + t * dy - cy) ** 2)


def swept_obstacle_contact(
    path: np.ndarray, obstacles: ObstacleArrays, radius: float, ground: float = 0.0
) -> np.ndarray:
    """(R, N) whether segment ``k`` of each env's path (R + 1, N, 3) came within ``radius``
    [m] of one of the env's real obstacles (signed distance <= radius)."""
    if not (obstacles.cylinders.shape[1] or obstacles.boxes.shape[1] or obstacles.spheres.shape[1]):
        return np.zeros((path.shape[0] - 1, path.shape[1]), dtype=bool)  # an open field
    path = np.ascontiguousarray(path, dtype=np.float64)
    box = oriented_boxes(obstacles.boxes)
    if _jit.backend() == "numba":
        return _sweep_kernel.swept_contact(
            path,
            obstacles.cylinders,
            obstacles.cylinder_mask,
            box,
            obstacles.box_mask,
            obstacles.spheres,
            obstacles.sphere_mask,
            float(radius),
            float(ground),
            GOLDEN_ITERATIONS,
        )
    a, b = path[:-1], path[1:]  # (R, N, 3)
    contact = np.zeros(a.shape[:2], dtype=bool)
    sph = obstacles.spheres
    if sph.shape[1]:
        dist = segment_point_distance(a[:, :, None], b[:, :, None], sph[None, :, :, 0:3])
        hit = (dist - sph[None, ..., 3] <= radius) & obstacles.sphere_mask[None]
        contact |= hit.any(axis=2)
    cyl = obstacles.cylinders
    if cyl.shape[1]:
        gap = _horizontal_gap(a[:, :, None], b[:, :, None], cyl[None, ..., 0], cyl[None, ..., 1])
        low = np.minimum(a[..., 2], b[..., 2])[:, :, None]
        near = (gap - cyl[None, ..., 2] <= radius) & (low - ground - cyl[None, ..., 3] <= radius)
        near &= obstacles.cylinder_mask[None]
        k, i, j = np.nonzero(near)
        if k.size:
            ci = cyl[i, j]
            value = _segment_min(a[k, i], b[k, i], lambda p: _cylinder_sdf(p, ci, ground))
            contact[k[value <= radius], i[value <= radius]] = True
    if box.shape[1]:  # cull: the box's world bounding box grown by the radius
        lo = np.minimum(a, b)[:, :, None]
        hi = np.maximum(a, b)[:, :, None]
        bc, bh = box[None, ..., 0:3], np.stack([*box_footprint(box), box[..., 5]], -1)[None]
        bh = bh + radius
        near = np.all((hi >= bc - bh) & (lo <= bc + bh), axis=-1) & obstacles.box_mask[None]
        k, i, j = np.nonzero(near)
        if k.size:
            bi = box[i, j]
            value = _segment_min(a[k, i], b[k, i], lambda p: _box_sdf(p, bi))
            contact[k[value <= radius], i[value <= radius]] = True
    return contact


__all__ = ["GOLDEN_ITERATIONS", "segment_point_distance", "swept_obstacle_contact"]
