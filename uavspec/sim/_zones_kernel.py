"""Compiled zone queries (numba), one point or segment at a time against every zone: the
numpy reference of :mod:`uavspec.sim.zones` written per point, with the same formulas.

Zones arrive flattened: ``kind`` (Z,) 0 polygon / 1 disc, ``lo, hi`` (Z,) a polygon's range of
edges in ``a, b`` (E, 2), ``disc`` (Z, 3) a disc's centre and radius (unused rows for
polygons)."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit(inline=True)
def _inside(
    x: float, y: float, z: int, kind: np.ndarray, lo: np.ndarray, hi: np.ndarray,
    a: np.ndarray, b: np.ndarray, disc: np.ndarray,
) -> bool:  # fmt: skip
    if kind[z] == 1:
        dx, dy = x - disc[z, 0], y - disc[z, 1]
        return dx * dx + dy * dy <= disc[z, 2] * disc[z, 2]
    odd = False
    for k in range(lo[z], hi[z]):
        ay, by = a[k, 1], b[k, 1]
        if (ay > y) != (by > y):
            x_at = a[k, 0] + (y - ay) * (b[k, 0] - a[k, 0]) / (by - ay)
            if x < x_at:
                odd = not odd
    return odd


@njit()
def point_queries(
    p: np.ndarray, kind: np.ndarray, lo: np.ndarray, hi: np.ndarray,
    a: np.ndarray, b: np.ndarray, disc: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """``inside`` (P, Z), ``distance`` (P, Z) to the boundary, ``nearest`` (P, Z, 2) boundary
    point, for points ``p`` (P, 2)."""
    n, nz = p.shape[0], kind.shape[0]
    inside = np.zeros((n, nz), dtype=np.bool_)
    distance = np.zeros((n, nz))
    nearest = np.zeros((n, nz, 2))
    for i in range(n):
        x, y = p[i, 0], p[i, 1]
        for z in range(nz):
            inside[i, z] = _inside(x, y, z, kind, lo, hi, a, b, disc)
            if kind[z] == 1:
                dx, dy = x - disc[z, 0], y - disc[z, 1]
                length = math.sqrt(dx * dx + dy * dy)
                ux, uy = (dx / length, dy / length) if length > 0.0 else (1.0, 0.0)
                distance[i, z] = abs(length - disc[z, 2])
                nearest[i, z, 0] = disc[z, 0] + disc[z, 2] * ux
                nearest[i, z, 1] = disc[z, 1] + disc[z, 2] * uy
                continue
            best = np.inf
            for k in range(lo[z], hi[z]):
                fx, fy = b[k, 0] - a[k, 0], b[k, 1] - a[k, 1]
                t = ((x - a[k, 0]) * fx + (y - a[k, 1]) * fy) / (fx * fx + fy * fy)
                t = min(max(t, 0.0), 1.0)
                qx, qy = a[k, 0] + t * fx, a[k, 1] + t * fy
                d2 = (x - qx) * (x - qx) + (y - qy) * (y - qy)
                if d2 < best:
                    best = d2
                    nearest[i, z, 0], nearest[i, z, 1] = qx, qy
            distance[i, z] = math.sqrt(best)
    return inside, distance, nearest


@njit()
def segment_queries(
    s: np.ndarray, e: np.ndarray, kind: np.ndarray, lo: np.ndarray, hi: np.ndarray,
    a: np.ndarray, b: np.ndarray, disc: np.ndarray,
) -> np.ndarray:  # fmt: skip
    """(P, Z) the fraction along each segment ``s -> e`` (P, 2) of its first point in each
    zone: 0 where ``s`` is inside, ``inf`` where it misses."""
    n, nz = s.shape[0], kind.shape[0]
    out = np.full((n, nz), np.inf)
    for i in range(n):
        sx, sy = s[i, 0], s[i, 1]
        dx, dy = e[i, 0] - sx, e[i, 1] - sy
        for z in range(nz):
            if _inside(sx, sy, z, kind, lo, hi, a, b, disc):
                out[i, z] = 0.0
                continue
            if kind[z] == 1:
                mx, my = sx - disc[z, 0], sy - disc[z, 1]
                qa = dx * dx + dy * dy
                qb = 2.0 * (dx * mx + dy * my)
                qc = mx * mx + my * my - disc[z, 2] * disc[z, 2]
                root = qb * qb - 4.0 * qa * qc
                if qa > 0.0 and root >= 0.0:
                    t0 = (-qb - math.sqrt(root)) / (2.0 * qa)
                    if 0.0 <= t0 <= 1.0:
                        out[i, z] = t0
                continue
            for k in range(lo[z], hi[z]):
                fx, fy = b[k, 0] - a[k, 0], b[k, 1] - a[k, 1]
                denom = dx * fy - dy * fx
                if denom == 0.0:
                    continue
                wx, wy = a[k, 0] - sx, a[k, 1] - sy
                t = (wx * fy - wy * fx) / denom
                u = (wx * dy - wy * dx) / denom
                if 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0 and t < out[i, z]:
                    out[i, z] = t
    return out
