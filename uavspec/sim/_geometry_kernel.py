"""Compiled ray casts and obstacle clearances (numba), one env at a time.

The same tests as the numpy reference in :mod:`uavspec.sim.geometry`, written per ray and per
obstacle: an obstacle is examined by a ray only when it is live (masked in and within the ray
length of the origin) and the reference's pre-test passes (the ray's horizontal line within
the trunk radius for cylinders, the bounding sphere for boxes, a real root for spheres).
Distances and tags agree with the reference to rounding (~1e-12); each env is computed from
its own row, so results do not depend on N.
"""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit, prange, use_parallel

EPS = 1e-12
TAG_NONE, TAG_GROUND, TAG_OBSTACLE, TAG_TARGET, TAG_BOUNDARY = 0, 1, 2, 3, 4
WALLS_NONE, WALLS_BOX, WALLS_CYLINDER = 0, 1, 2


@njit()
def _nonzero(d: float) -> float:
    """``d`` pushed away from 0 to at least ±1e-12 (sign kept)."""
    return math.copysign(max(abs(d), EPS), d)


@njit()
def _sphere_t(
    ox: float,
    oy: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
    cx: float,
    cy: float,
    cz: float,
    radius: float,
) -> float:
    """``max(-b - sqrt(b^2 - c), 0)``, ``b = d.(o - centre)``, ``c = |o - centre|^2 - r^2``;
    inf when the line misses the sphere or it lies behind the origin."""
    px, py, pz = ox - cx, oy - cy, oz - cz
    b = dx * px + dy * py + dz * pz
    disc = b * b - (px * px + py * py + pz * pz - radius * radius)
    if not disc >= 0:
        return math.inf
    sq = math.sqrt(disc)
    return max(-b - sq, 0.0) if sq - b >= 0 else math.inf


@njit()
def _cylinder_t(
    rx: float,
    ry: float,
    oz: float,
    dx: float,
    dy: float,
    dz: float,
    aa: float,
    radius: float,
    top: float,
    ground: float,
) -> float:
    """Entry distance into a vertical cylinder on ``[ground, top]`` whose axis is at ``-(rx,
    ry)`` from the origin; inf on a miss. ``aa = max(dx^2 + dy^2, 1e-12)``."""
    bb = rx * dx + ry * dy
    disc = bb * bb - aa * (rx * rx + ry * ry - radius * radius)
    sq = math.sqrt(max(disc, 0.0))
    dzn = _nonzero(dz)
    za = (ground - oz) / dzn
    zb = (top - oz) / dzn
    entry = max(max((-bb - sq) / aa, min(za, zb)), 0.0)
    leave = min((sq - bb) / aa, max(za, zb))
    return entry if disc >= 0 and leave >= entry else math.inf


@njit()
def _box_t(
    ox: float, oy: float, oz: float, dx: float, dy: float, dz: float, box: np.ndarray
) -> float:
    """Entry distance into the box (centre, half extents) by the slab method; inf on a miss."""
    px, py, pz = ox - box[0], oy - box[1], oz - box[2]
    c = px * px + py * py + pz * pz - (box[3] * box[3] + box[4] * box[4] + box[5] * box[5])
    b = dx * px + dy * py + dz * pz
    if not b * b >= c:
        return math.inf
    entry, leave = -math.inf, math.inf
    for k in range(3):
        d = _nonzero((dx, dy, dz)[k])
        rel = box[k] - (ox, oy, oz)[k]
        lo, hi = (rel - box[k + 3]) / d, (rel + box[k + 3]) / d
        entry = max(entry, min(lo, hi))
        leave = min(leave, max(lo, hi))
    entry = max(entry, 0.0)
    return entry if leave >= entry else math.inf


@njit()
def _walls_t(ox: float, oy: float, dx: float, dy: float, kind: int, walls: np.ndarray) -> float:
    """Distance at which the ray leaves the world through a wall; 0 when already outside.

    ``walls`` = (x0, x1, y0, y1) for a box, (cx, cy, radius, 0) for a cylinder."""
    if kind == WALLS_BOX:
        x0, x1, y0, y1 = walls[0], walls[1], walls[2], walls[3]
        if ox < x0 or ox > x1 or oy < y0 or oy > y1:
            return 0.0
        dxn, dyn = _nonzero(dx), _nonzero(dy)
        return min(max((x0 - ox) / dxn, (x1 - ox) / dxn), max((y0 - oy) / dyn, (y1 - oy) / dyn))
    rx, ry = ox - walls[0], oy - walls[1]
    c = rx * rx + ry * ry - walls[2] ** 2
    if c > 0:
        return 0.0
    a = dx * dx + dy * dy
    if a < EPS:
        return math.inf
    b = rx * dx + ry * dy
    return (-b + math.sqrt(max(b * b - a * c, 0.0))) / max(a, EPS)


@njit()
def _cast_env(
    i: int,
    origins: np.ndarray,
    directions: np.ndarray,
    max_length: float,
    ground: float,
    cyl: np.ndarray,
    cyl_live: np.ndarray,
    near: np.ndarray,
    box: np.ndarray,
    box_live: np.ndarray,
    sph: np.ndarray,
    sph_live: np.ndarray,
    target: np.ndarray,
    target_radius: float,
    ceiling: float,
    has_ceiling: bool,
    walls_kind: int,
    walls: np.ndarray,
    dist: np.ndarray,
    tag: np.ndarray,
) -> None:
    """All rays of env ``i``: fills row ``i`` of ``dist`` and ``tag``; marks live obstacles.

    The live cylinders are gathered first into ``near[i]`` = (rx, ry, radius, top) columns,
    with ``(rx, ry)`` the origin minus the axis, so each ray's line test reads four numbers."""
    ox, oy, oz = origins[i, 0], origins[i, 1], origins[i, 2]
    live = 0
    for k in range(cyl.shape[1]):
        c0, c1, c2, c3 = cyl[i, k, 0], cyl[i, k, 1], cyl[i, k, 2], cyl[i, k, 3]
        rho = math.hypot(ox - c0, oy - c1) - c2
        gap = math.hypot(max(rho, 0.0), max(oz - ground - c3, 0.0))
        if cyl_live[i, k] and gap <= max_length:
            near[i, 0, live], near[i, 1, live] = ox - c0, oy - c1
            near[i, 2, live], near[i, 3, live] = c2, ground + c3
            live += 1
    crx, cry, crad, ctop = near[i, 0], near[i, 1], near[i, 2], near[i, 3]
    for k in range(box.shape[1]):
        b = box[i, k]
        q0 = max(abs(ox - b[0]) - b[3], 0.0)
        q1 = max(abs(oy - b[1]) - b[4], 0.0)
        q2 = max(abs(oz - b[2]) - b[5], 0.0)
        box_live[i, k] = box_live[i, k] and math.sqrt(q0 * q0 + q1 * q1 + q2 * q2) <= max_length
    for k in range(sph.shape[1]):
        s = sph[i, k]
        px, py, pz = ox - s[0], oy - s[1], oz - s[2]
        gap = math.sqrt(px * px + py * py + pz * pz) - s[3]
        sph_live[i, k] = sph_live[i, k] and gap <= max_length
    for j in range(directions.shape[1]):
        dx, dy, dz = directions[i, j, 0], directions[i, j, 1], directions[i, j, 2]
        # ground: the solid half-space below z = ground
        if oz <= ground:
            best, code = 0.0, TAG_GROUND
        else:
            best = (ground - oz) / _nonzero(dz) if dz < 0 else math.inf
            code = TAG_GROUND
        # obstacles: the nearest entry over every live one
        hit = math.inf
        a = dx * dx + dy * dy
        aa = max(a, EPS)
        inv = 1.0 / math.sqrt(aa)
        nx, ny = dy * inv, dx * -inv
        for k in range(live):
            rx, ry = crx[k], cry[k]
            if abs(nx * rx + ny * ry) <= crad[k]:
                hit = min(hit, _cylinder_t(rx, ry, oz, dx, dy, dz, aa, crad[k], ctop[k], ground))
        for k in range(box.shape[1]):
            if box_live[i, k]:
                hit = min(hit, _box_t(ox, oy, oz, dx, dy, dz, box[i, k]))
        for k in range(sph.shape[1]):
            if sph_live[i, k]:
                s = sph[i, k]
                hit = min(hit, _sphere_t(ox, oy, oz, dx, dy, dz, s[0], s[1], s[2], s[3]))
        if hit < best:
            best, code = hit, TAG_OBSTACLE
        t = _sphere_t(
            ox, oy, oz, dx, dy, dz, target[i, 0], target[i, 1], target[i, 2], target_radius
        )
        if t < best:
            best, code = t, TAG_TARGET
        if has_ceiling:
            t = (ceiling - oz) / _nonzero(dz) if dz > 0 else math.inf
            if oz >= ceiling:
                t = 0.0
            if t < best:
                best, code = t, TAG_BOUNDARY
        if walls_kind != WALLS_NONE:
            t = _walls_t(ox, oy, dx, dy, walls_kind, walls)
            if t < best:
                best, code = t, TAG_BOUNDARY
        if best > max_length:
            best, code = max_length, TAG_NONE
        dist[i, j] = best
        tag[i, j] = code


@njit()
def _cast_serial(
    origins, directions, max_length, ground, cyl, cyl_live, near, box, box_live, sph, sph_live,
    target, target_radius, ceiling, has_ceiling, walls_kind, walls, dist, tag,
):  # fmt: skip
    for i in range(origins.shape[0]):
        _cast_env(
            i, origins, directions, max_length, ground, cyl, cyl_live, near, box, box_live, sph,
            sph_live, target, target_radius, ceiling, has_ceiling, walls_kind, walls, dist, tag,
        )  # fmt: skip


@njit(parallel=True)
def _cast_parallel(
    origins, directions, max_length, ground, cyl, cyl_live, near, box, box_live, sph, sph_live,
    target, target_radius, ceiling, has_ceiling, walls_kind, walls, dist, tag,
):  # fmt: skip
    for i in prange(origins.shape[0]):
        _cast_env(
            i, origins, directions, max_length, ground, cyl, cyl_live, near, box, box_live, sph,
            sph_live, target, target_radius, ceiling, has_ceiling, walls_kind, walls, dist, tag,
        )  # fmt: skip


def _f64(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def cast_rays(
    origins: np.ndarray,
    directions: np.ndarray,
    max_length: float,
    ground: float,
    obstacles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    target: np.ndarray,
    target_radius: float,
    ceiling: float | None,
    walls: tuple[int, np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """``(dist, tag)`` (N, R) as :func:`uavspec.sim.geometry.cast_rays` returns them.

    ``obstacles`` = (cylinders, cylinder_mask, boxes, box_mask, spheres, sphere_mask);
    ``walls`` = (``WALLS_*`` code, parameters) as :func:`_walls_t` reads them."""
    cyl, cyl_mask, box, box_mask, sph, sph_mask = obstacles
    origins, directions = _f64(origins), _f64(directions)
    n, r = directions.shape[:2]
    dist = np.empty((n, r))
    tag = np.empty((n, r), dtype=np.int8)
    kernel = _cast_parallel if use_parallel(n) else _cast_serial
    kernel(
        origins, directions, float(max_length), float(ground),
        _f64(cyl), np.array(cyl_mask, dtype=np.bool_), np.empty((n, 4, cyl.shape[1])), _f64(box),
        np.array(box_mask, dtype=np.bool_), _f64(sph), np.array(sph_mask, dtype=np.bool_),
        _f64(np.broadcast_to(target, (n, 3))), float(target_radius),
        0.0 if ceiling is None else float(ceiling), ceiling is not None,
        walls[0], _f64(walls[1]), dist, tag,
    )  # fmt: skip
    return dist, tag


@njit()
def _box_sdf(q0: float, q1: float, q2: float) -> float:
    """Signed distance from per-axis excess ``q``: ``|max(q, 0)| + min(max_i q_i, 0)``."""
    a, b, c = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    return math.sqrt(a * a + b * b + c * c) + min(max(max(q0, q1), q2), 0.0)


@njit()
def _clearance_env(
    i: int,
    points: np.ndarray,
    ground: float,
    cyl: np.ndarray,
    cyl_mask: np.ndarray,
    box: np.ndarray,
    box_mask: np.ndarray,
    sph: np.ndarray,
    sph_mask: np.ndarray,
    out: np.ndarray,
) -> None:
    px, py, pz = points[i, 0], points[i, 1], points[i, 2]
    best = math.inf
    for k in range(cyl.shape[1]):
        if cyl_mask[i, k]:
            c = cyl[i, k]
            half = 0.5 * c[3]
            q0 = math.hypot(px - c[0], py - c[1]) - c[2]
            q1 = abs(pz - ground - half) - half
            a, b = max(q0, 0.0), max(q1, 0.0)
            best = min(best, math.sqrt(a * a + b * b) + min(max(q0, q1), 0.0))
    for k in range(box.shape[1]):
        if box_mask[i, k]:
            b = box[i, k]
            d = _box_sdf(abs(px - b[0]) - b[3], abs(py - b[1]) - b[4], abs(pz - b[2]) - b[5])
            best = min(best, d)
    for k in range(sph.shape[1]):
        if sph_mask[i, k]:
            s = sph[i, k]
            x, y, z = px - s[0], py - s[1], pz - s[2]
            best = min(best, math.sqrt(x * x + y * y + z * z) - s[3])
    out[i] = best


@njit()
def _clearance_serial(points, ground, cyl, cyl_mask, box, box_mask, sph, sph_mask, out):
    for i in range(points.shape[0]):
        _clearance_env(i, points, ground, cyl, cyl_mask, box, box_mask, sph, sph_mask, out)


def obstacle_clearance(
    points: np.ndarray,
    obstacles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    ground: float,
) -> np.ndarray:
    """(N,) signed distance to the nearest obstacle, as :func:`uavspec.sim.geometry.
    obstacle_clearance` returns it (serial: one short loop per env)."""
    cyl, cyl_mask, box, box_mask, sph, sph_mask = obstacles
    points = _f64(points)
    out = np.empty(points.shape[0])
    _clearance_serial(
        points, float(ground), _f64(cyl), np.ascontiguousarray(cyl_mask, dtype=np.bool_),
        _f64(box), np.ascontiguousarray(box_mask, dtype=np.bool_), _f64(sph),
        np.ascontiguousarray(sph_mask, dtype=np.bool_), out,
    )  # fmt: skip
    return out


__all__ = ["WALLS_BOX", "WALLS_CYLINDER", "WALLS_NONE", "cast_rays", "obstacle_clearance"]
