"""Compiled swept contact tests (numba), one env at a time: the tests of
:mod:`uavspec.sim.sweep` written per segment and per obstacle, with one more cull that skips only
sure misses (an obstacle whose bounding box, grown by the body radius, misses the bounding box
of the env's whole path). Contacts agree with the numpy reference."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._geometry_kernel import box_excess
from uavspec.sim._jit import njit, prange, use_parallel

_INV_PHI = 0.6180339887498949


@njit()
def _cylinder_sdf(x: float, y: float, z: float, c: np.ndarray, ground: float) -> float:
    half = 0.5 * c[3]
    qr = math.sqrt((x - c[0]) ** 2 + (y - c[1]) ** 2) - c[2]
    qz = abs(z - ground - half) - half
    outside = math.sqrt(max(qr, 0.0) ** 2 + max(qz, 0.0) ** 2)
    return outside + min(max(qr, qz), 0.0)


@njit()
def _box_sdf(x: float, y: float, z: float, b: np.ndarray) -> float:
    q0, q1, q2 = box_excess(x, y, z, b)
    outside = math.sqrt(max(q0, 0.0) ** 2 + max(q1, 0.0) ** 2 + max(q2, 0.0) ** 2)
    return outside + min(max(q0, max(q1, q2)), 0.0)


@njit()
def _sdf(kind: int, x: float, y: float, z: float, o: np.ndarray, ground: float) -> float:
    if kind == 0:
        return _cylinder_sdf(x, y, z, o, ground)
    return _box_sdf(x, y, z, o)


@njit()
def _segment_min(
    kind: int, a: np.ndarray, b: np.ndarray, o: np.ndarray, ground: float, iterations: int
) -> float:
    """Golden-section minimum of the convex signed distance along ``a``-``b``."""
    d0, d1, d2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    lo, hi = 0.0, 1.0
    for _ in range(iterations):
        t1 = hi - _INV_PHI * (hi - lo)
        t2 = lo + _INV_PHI * (hi - lo)
        f1 = _sdf(kind, a[0] + t1 * d0, a[1] + t1 * d1, a[2] + t1 * d2, o, ground)
        f2 = _sdf(kind, a[0] + t2 * d0, a[1] + t2 * d1, a[2] + t2 * d2, o, ground)
        if f1 <= f2:
            hi = t2
        else:
            lo = t1
    best = min(_sdf(kind, a[0], a[1], a[2], o, ground), _sdf(kind, b[0], b[1], b[2], o, ground))
    best = min(best, _sdf(kind, a[0] + lo * d0, a[1] + lo * d1, a[2] + lo * d2, o, ground))
    return min(best, _sdf(kind, a[0] + hi * d0, a[1] + hi * d1, a[2] + hi * d2, o, ground))


@njit()
def _horizontal_gap(a: np.ndarray, b: np.ndarray, cx: float, cy: float) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    dd = dx * dx + dy * dy
    t = 0.0
    if dd > 0.0:
        t = min(max(((cx - a[0]) * dx + (cy - a[1]) * dy) / max(dd, 1e-300), 0.0), 1.0)
    return math.sqrt((a[0] + t * dx - cx) ** 2 + (a[1] + t * dy - cy) ** 2)


@njit()
def _sphere_gap(a: np.ndarray, b: np.ndarray, s: np.ndarray) -> float:
    d0, d1, d2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    dd = d0 * d0 + d1 * d1 + d2 * d2
    t = 0.0
    if dd > 0.0:
        t = ((s[0] - a[0]) * d0 + (s[1] - a[1]) * d1 + (s[2] - a[2]) * d2) / max(dd, 1e-300)
        t = min(max(t, 0.0), 1.0)
    e0, e1, e2 = a[0] + t * d0 - s[0], a[1] + t * d1 - s[1], a[2] + t * d2 - s[2]
    return math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) - s[3]


@njit()
def _env_contact(i, path, cyl, cyl_mask, box, box_mask, sph, sph_mask, r, ground, it, out):
    n_seg = path.shape[0] - 1
    lo0, lo1, lo2 = path[0, i, 0], path[0, i, 1], path[0, i, 2]
    hi0, hi1, hi2 = lo0, lo1, lo2
    for k in range(1, n_seg + 1):
        lo0, lo1, lo2 = min(lo0, path[k, i, 0]), min(lo1, path[k, i, 1]), min(lo2, path[k, i, 2])
        hi0, hi1, hi2 = max(hi0, path[k, i, 0]), max(hi1, path[k, i, 1]), max(hi2, path[k, i, 2])
    for j in range(cyl.shape[1]):
        if not cyl_mask[i, j]:
            continue
        c = cyl[i, j]
        reach = c[2] + r
        if c[0] + reach < lo0 or c[0] - reach > hi0 or c[1] + reach < lo1 or c[1] - reach > hi1:
            continue
        if lo2 - ground - c[3] > r:
            continue
        for k in range(n_seg):
            if out[k, i]:
                continue
            a, b = path[k, i], path[k + 1, i]
            if _horizontal_gap(a, b, c[0], c[1]) - c[2] > r:
                continue
            if min(a[2], b[2]) - ground - c[3] > r:
                continue
            if _segment_min(0, a, b, c, ground, it) <= r:
                out[k, i] = True
    for j in range(box.shape[1]):
        if not box_mask[i, j]:
            continue
        o = box[i, j]  # cull: its world bounding box, grown by r
        cs, sn = abs(o[6]), abs(o[7])
        e0, e1, e2 = cs * o[3] + sn * o[4] + r, sn * o[3] + cs * o[4] + r, o[5] + r
        for k in range(n_seg):
            if out[k, i]:
                continue
            a, b = path[k, i], path[k + 1, i]
            if max(a[0], b[0]) < o[0] - e0 or min(a[0], b[0]) > o[0] + e0:
                continue
            if max(a[1], b[1]) < o[1] - e1 or min(a[1], b[1]) > o[1] + e1:
                continue
            if max(a[2], b[2]) < o[2] - e2 or min(a[2], b[2]) > o[2] + e2:
                continue
            if _segment_min(1, a, b, o, ground, it) <= r:
                out[k, i] = True
    for j in range(sph.shape[1]):
        if not sph_mask[i, j]:
            continue
        for k in range(n_seg):
            if not out[k, i] and _sphere_gap(path[k, i], path[k + 1, i], sph[i, j]) <= r:
                out[k, i] = True


@njit()
def _contact_serial(path, cyl, cm, box, bm, sph, sm, r, ground, it, out):
    for i in range(path.shape[1]):
        _env_contact(i, path, cyl, cm, box, bm, sph, sm, r, ground, it, out)


@njit(parallel=True)
def _contact_parallel(path, cyl, cm, box, bm, sph, sm, r, ground, it, out):
    for i in prange(path.shape[1]):
        _env_contact(i, path, cyl, cm, box, bm, sph, sm, r, ground, it, out)


def swept_contact(
    path: np.ndarray,
    cylinders: np.ndarray,
    cylinder_mask: np.ndarray,
    boxes: np.ndarray,
    box_mask: np.ndarray,
    spheres: np.ndarray,
    sphere_mask: np.ndarray,
    radius: float,
    ground: float,
    iterations: int,
) -> np.ndarray:
    """(R, N) contacts of the path (R + 1, N, 3); see :func:`uavspec.sim.sweep.swept_obstacle_contact`."""
    out = np.zeros((path.shape[0] - 1, path.shape[1]), dtype=np.bool_)
    args = (
        np.ascontiguousarray(path, dtype=np.float64),
        np.ascontiguousarray(cylinders, dtype=np.float64),
        np.ascontiguousarray(cylinder_mask, dtype=np.bool_),
        np.ascontiguousarray(boxes, dtype=np.float64),
        np.ascontiguousarray(box_mask, dtype=np.bool_),
        np.ascontiguousarray(spheres, dtype=np.float64),
        np.ascontiguousarray(sphere_mask, dtype=np.bool_),
    )
    kernel = _contact_parallel if use_parallel(path.shape[1]) else _contact_serial
    kernel(*args, radius, ground, iterations, out)
    return out


__all__ = ["swept_contact"]
