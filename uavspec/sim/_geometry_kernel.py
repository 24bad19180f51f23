"""Compiled ray casts and obstacle clearances (numba), one env at a time.

The same tests as the numpy reference in :mod:`uavspec.sim.geometry`, written per ray and per
obstacle: an obstacle is examined by a ray only when it is live (masked in and within the ray
length of the origin) and the reference's pre-test passes (the ray's horizontal line within
the trunk radius for cylinders, the bounding sphere for boxes, a real root for spheres). Boxes
are (centre, half extents, cos yaw, sin yaw), tested in their own frame as in the reference.
More culls skip only sure misses: a trunk behind a ray cast from outside it, the line test of
a whole group of rays that share one horizontal direction (:func:`ray_groups`), every trunk
outside the fan of the rays' horizontal directions (:func:`ray_fan`), and a box world's walls
while they are surely farther than the nearest hit so far.
Distances and tags agree with the reference to rounding (~1e-12; ``sqrt(x² + y²)`` stands for
numpy's ``hypot``, ~1 ulp apart at these scales); each env is computed from its own row, so
results do not depend on N.
"""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit, prange, use_parallel
from uavspec.sim.types import oriented_boxes

EPS = 1e-12
TAG_NONE, TAG_GROUND, TAG_OBSTACLE, TAG_TARGET, TAG_BOUNDARY = 0, 1, 2, 3, 4
WALLS_NONE, WALLS_BOX, WALLS_CYLINDER = 0, 1, 2
GROUP_MARGIN = 1e-9
"""Relative slack of a ray group's shared line test [m per m of offset]: rays of one group
differ in their horizontal normals by rounding (~1e-16), a million times less."""


def ray_groups(directions: np.ndarray | None, n_rays: int) -> tuple[np.ndarray, np.ndarray]:
    """``(members, starts)`` (int64) grouping rays (R, 3) by their horizontal direction: rays
    whose unit ``(x, y)`` agree to 1e-12 (e.g. one azimuth at several elevations, turned about
    the vertical together) form a group; vertical rays and ``directions=None`` give one group
    per ray. Valid for world directions only while every env turns the rays about z alone."""
    if directions is None:
        return np.arange(n_rays), np.arange(n_rays + 1)
    xy = np.asarray(directions, dtype=np.float64)[:, :2]
    norm = np.hypot(xy[:, 0], xy[:, 1])
    keys: dict[tuple[float, float] | int, list[int]] = {}
    for j in range(n_rays):
        key: tuple[float, float] | int = j
        if norm[j] > 1e-6:
            ux, uy = xy[j] / norm[j]
            key = (round(float(ux), 12), round(float(uy), 12))
        keys.setdefault(key, []).append(j)
    members = np.array([j for group in keys.values() for j in group], dtype=np.int64)
    starts = np.cumsum([0, *(len(group) for group in keys.values())]).astype(np.int64)
    return members, starts


FAN_MAX_DEGREES = 179.0
"""Widest fan of horizontal ray directions that :func:`ray_fan` bounds (its cone is convex)."""


def ray_fan(directions: np.ndarray | None) -> np.ndarray:
    """``(first, last)`` (int64): two rays whose horizontal directions bound every ray's, the
    arc from ``first`` counter-clockwise to ``last`` (at most :data:`FAN_MAX_DEGREES`) holding
    them all; ``(-1, -1)`` when there is no such fan (``None``, a vertical ray, a wider spread).
    Valid for world directions only while every env turns the rays about z alone."""
    none = np.array([-1, -1], dtype=np.int64)
    if directions is None or len(directions) == 0:
        return none
    xy = np.asarray(directions, dtype=np.float64)[:, :2]
    if np.hypot(xy[:, 0], xy[:, 1]).min() <= 1e-6:
        return none
    angle = np.degrees(np.arctan2(xy[:, 1], xy[:, 0]))
    order = np.argsort(angle, kind="stable")
    ring = angle[order]
    gaps = np.diff(np.concatenate([ring, ring[:1] + 360.0]))  # gap after each sorted ray
    widest = int(np.argmax(gaps))
    if 360.0 - gaps[widest] > FAN_MAX_DEGREES:
        return none
    return np.array([order[(widest + 1) % len(order)], order[widest]], dtype=np.int64)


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
    """Entry distance into the box (centre, half extents, cos yaw, sin yaw) by the slab method
    in its frame (the ray turned by ``-yaw`` about the centre; as it is at yaw 0); inf on a
    miss."""
    px, py, pz = ox - box[0], oy - box[1], oz - box[2]
    c = px * px + py * py + pz * pz - (box[3] * box[3] + box[4] * box[4] + box[5] * box[5])
    b = dx * px + dy * py + dz * pz
    if not b * b >= c:
        return math.inf
    rx, ry, rz = box[0] - ox, box[1] - oy, box[2] - oz
    cs, sn = box[6], box[7]
    if cs != 1.0 or sn != 0.0:
        rx, ry = cs * rx + sn * ry, cs * ry - sn * rx
        dx, dy = cs * dx + sn * dy, cs * dy - sn * dx
    entry, leave = -math.inf, math.inf
    for k in range(3):
        d = _nonzero((dx, dy, dz)[k])
        rel = (rx, ry, rz)[k]
        lo, hi = (rel - box[k + 3]) / d, (rel + box[k + 3]) / d
        entry = max(entry, min(lo, hi))
        leave = min(leave, max(lo, hi))
    entry = max(entry, 0.0)
    return entry if leave >= entry else math.inf


@njit()
def box_excess(x: float, y: float, z: float, b: np.ndarray) -> tuple[float, float, float]:
    """Per-axis excess ``|p'| - h`` of the point over the box ``b`` (centre, half extents, cos
    yaw, sin yaw), ``p'`` the point in the box's frame (exact at yaw 0)."""
    ex, ey = x - b[0], y - b[1]
    lx, ly = b[6] * ex + b[7] * ey, b[6] * ey - b[7] * ex
    return abs(lx) - b[3], abs(ly) - b[4], abs(z - b[2]) - b[5]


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


@njit(inline=True)
def _cast_env(
    i: int,
    origins: np.ndarray,
    directions: np.ndarray,
    max_length: float,
    ground: float,
    cyl: np.ndarray,
    cyl_mask: np.ndarray,
    box: np.ndarray,
    box_mask: np.ndarray,
    sph: np.ndarray,
    sph_mask: np.ndarray,
    target: np.ndarray,
    target_radius: float,
    ceiling: float,
    has_ceiling: bool,
    walls_kind: int,
    walls: np.ndarray,
    groups: tuple,
    fan: np.ndarray,
    scratch: tuple,
    dist: np.ndarray,
    tag: np.ndarray,
) -> None:
    """All rays ``directions`` (R, 3) of env ``i`` (row ``i`` of the other arrays): fills
    ``dist`` (R,) and ``tag`` (R,).

    ``scratch`` = ``(near, lines, box_live, sph_live)``, per-env work arrays reused from env to
    env (so they stay in L1 cache): the live cylinders are gathered first into ``near`` (4, K)
    = (rx, ry, radius, top) columns, ``(rx, ry)`` the origin minus the axis, and each ray's
    horizontal line into ``lines`` (3, R) = (unit normal x, y, ``max(dx² + dy², 1e-12)``);
    then every live cylinder is tested against every ray (the nearest entry so far kept in
    ``dist``: a min, so the order does not change it), then boxes, spheres, target, ground and
    boundary.

    ``groups`` = ``(members, starts)``: the rays ``members[starts[g]:starts[g + 1]]`` share one
    horizontal direction (to rounding; see :func:`ray_groups`), so a trunk whose line test
    fails for the group's first ray, with a margin far above rounding, fails for all of them
    and they are skipped together.

    ``fan`` = ``(first, last)`` (:func:`ray_fan`; ``first < 0``: none): every ray's horizontal
    direction lies in the arc from ray ``first`` counter-clockwise to ray ``last`` (under
    180 degrees), so a ray's horizontal half-line, and with it any hit, stays in that convex
    cone; a trunk whose circle lies wholly outside one of its two half-planes (beyond the
    radius and the group margin) is a sure miss for every ray and is not gathered."""
    near, lines, box_live, sph_live = scratch
    members, starts = groups
    ox, oy, oz = origins[i, 0], origins[i, 1], origins[i, 2]
    n_rays = directions.shape[0]
    for j in range(n_rays):
        dx, dy = directions[j, 0], directions[j, 1]
        aa = max(dx * dx + dy * dy, EPS)
        inv = 1.0 / math.sqrt(aa)
        lines[0, j], lines[1, j], lines[2, j] = dy * inv, dx * -inv, aa
        dist[j] = math.inf
    # the fan's edges as lines: n . (origin - axis) is the axis' offset to the left of each
    edged = fan[0] >= 0
    lo, hi = max(fan[0], 0), max(fan[1], 0)
    lo0, lo1, hi0, hi1 = lines[0, lo], lines[1, lo], lines[0, hi], lines[1, hi]
    live = 0
    for k in range(cyl.shape[1]):
        c0, c1, c2, c3 = cyl[i, k, 0], cyl[i, k, 1], cyl[i, k, 2], cyl[i, k, 3]
        ex, ey = ox - c0, oy - c1
        rho = math.sqrt(ex * ex + ey * ey) - c2  # hypot without its scaling: ~4x cheaper
        ez = max(oz - ground - c3, 0.0)
        rho = max(rho, 0.0)
        gap = math.sqrt(rho * rho + ez * ez)
        reach = c2 + GROUP_MARGIN * (abs(ex) + abs(ey) + 1.0)
        ahead = (not lo0 * ex + lo1 * ey < -reach) & (not hi0 * ex + hi1 * ey > reach)
        # branch-free: always write slot `live`, keep it only when the cylinder is live
        near[0, live], near[1, live], near[2, live], near[3, live] = ex, ey, c2, ground + c3
        live += 1 if cyl_mask[i, k] and gap <= max_length and (ahead or not edged) else 0
    for k in range(box.shape[1]):
        q0, q1, q2 = box_excess(ox, oy, oz, box[i, k])
        q0, q1, q2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
        box_live[k] = box_mask[i, k] and math.sqrt(q0 * q0 + q1 * q1 + q2 * q2) <= max_length
    for k in range(sph.shape[1]):
        px, py, pz = ox - sph[i, k, 0], oy - sph[i, k, 1], oz - sph[i, k, 2]
        gap = math.sqrt(px * px + py * py + pz * pz) - sph[i, k, 3]
        sph_live[k] = sph_mask[i, k] and gap <= max_length
    for k in range(live):
        rx, ry, radius, top = near[0, k], near[1, k], near[2, k], near[3, k]
        # From outside the trunk's circle, a trunk behind the ray (``b = r.d > 0``) is a miss
        # (``sqrt(disc) < b``: it leaves before it enters), so those are skipped too.
        outside = rx * rx + ry * ry > radius * radius
        reach = radius + GROUP_MARGIN * (abs(rx) + abs(ry) + 1.0)
        for g in range(starts.shape[0] - 1):
            first = members[starts[g]]
            if not abs(lines[0, first] * rx + lines[1, first] * ry) <= reach:
                continue
            for m in range(starts[g], starts[g + 1]):
                j = members[m]
                if not abs(lines[0, j] * rx + lines[1, j] * ry) <= radius or (
                    outside and rx * directions[j, 0] + ry * directions[j, 1] > 0.0
                ):
                    continue
                dx, dy, dz = directions[j, 0], directions[j, 1], directions[j, 2]
                t = _cylinder_t(rx, ry, oz, dx, dy, dz, lines[2, j], radius, top, ground)
                dist[j] = min(dist[j], t)
    wall_x0 = wall_x1 = wall_y0 = wall_y1 = 0.0  # a box world's walls: distances inside
    walled = False  # inside a box world (outside, the walls are at 0: never skipped)
    if walls_kind == WALLS_BOX:
        wall_x0, wall_x1 = ox - walls[0], walls[1] - ox
        wall_y0, wall_y1 = oy - walls[2], walls[3] - oy
        walled = wall_x0 >= 0 and wall_x1 >= 0 and wall_y0 >= 0 and wall_y1 >= 0
    for j in range(n_rays):
        dx, dy, dz = directions[j, 0], directions[j, 1], directions[j, 2]
        # ground: the solid half-space below z = ground
        if oz <= ground:
            best, code = 0.0, TAG_GROUND
        else:
            best = (ground - oz) / _nonzero(dz) if dz < 0 else math.inf
            code = TAG_GROUND
        # obstacles: the nearest entry over every live one
        hit = dist[j]
        for k in range(box.shape[1]):
            if box_live[k]:
                hit = min(hit, _box_t(ox, oy, oz, dx, dy, dz, box[i, k]))
        for k in range(sph.shape[1]):
            if sph_live[k]:
                c = sph[i, k]
                hit = min(hit, _sphere_t(ox, oy, oz, dx, dy, dz, c[0], c[1], c[2], c[3]))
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
            # a box's walls are at least the distance to the nearer wall ahead along x and y
            # divided by max(|dx|, |dy|) away: beyond the best so far (or the ray length)
            # they cannot change the reading, and their divisions are skipped
            far = False
            if walled:
                bx = wall_x1 if math.copysign(1.0, dx) > 0 else wall_x0
                by = wall_y1 if math.copysign(1.0, dy) > 0 else wall_y0
                scale = max(max(abs(dx), abs(dy)), EPS)
                far = min(bx, by) * (1.0 - 1e-9) > min(best, max_length) * scale
            if not far:
                t = _walls_t(ox, oy, dx, dy, walls_kind, walls)
                if t < best:
                    best, code = t, TAG_BOUNDARY
        if best > max_length:
            best, code = max_length, TAG_NONE
        dist[j] = best
        tag[j] = code


@njit()
def cast_scratch(n_rays: int, cyl: np.ndarray, box: np.ndarray, sph: np.ndarray) -> tuple:
    """Fresh per-env work arrays for :func:`_cast_env`."""
    return (
        np.empty((4, cyl.shape[1])),
        np.empty((3, n_rays)),
        np.empty(box.shape[1], dtype=np.bool_),
        np.empty(sph.shape[1], dtype=np.bool_),
    )


@njit()
def _cast_serial(
    origins, directions, max_length, ground, cyl, cyl_mask, box, box_mask, sph, sph_mask,
    target, target_radius, ceiling, has_ceiling, walls_kind, walls, groups, fan, dist, tag,
):  # fmt: skip
    scratch = cast_scratch(directions.shape[1], cyl, box, sph)
    for i in range(origins.shape[0]):
        _cast_env(
            i, origins, directions[i], max_length, ground, cyl, cyl_mask, box, box_mask, sph,
            sph_mask, target, target_radius, ceiling, has_ceiling, walls_kind, walls, groups,
            fan, scratch, dist[i], tag[i],
        )  # fmt: skip


# a prange body calls the plain (not inlined) function: numba's inlining and parfors do not mix
_cast_env_call = njit()(getattr(_cast_env, "py_func", _cast_env))


@njit(parallel=True)
def _cast_parallel(
    origins, directions, max_length, ground, cyl, cyl_mask, box, box_mask, sph, sph_mask,
    target, target_radius, ceiling, has_ceiling, walls_kind, walls, groups, fan, dist, tag,
):  # fmt: skip
    for i in prange(origins.shape[0]):
        scratch = cast_scratch(directions.shape[1], cyl, box, sph)
        _cast_env_call(
            i, origins, directions[i], max_length, ground, cyl, cyl_mask, box, box_mask, sph,
            sph_mask, target, target_radius, ceiling, has_ceiling, walls_kind, walls, groups,
            fan, scratch, dist[i], tag[i],
        )  # fmt: skip


def _f64(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _bool(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.bool_)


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
    box = oriented_boxes(box)
    origins, directions = _f64(origins), _f64(directions)
    n, r = directions.shape[:2]
    dist = np.empty((n, r))
    tag = np.empty((n, r), dtype=np.int8)
    kernel = _cast_parallel if use_parallel(n) else _cast_serial
    kernel(
        origins, directions, float(max_length), float(ground),
        _f64(cyl), _bool(cyl_mask), _f64(box), _bool(box_mask), _f64(sph), _bool(sph_mask),
        _f64(np.broadcast_to(target, (n, 3))), float(target_radius),
        0.0 if ceiling is None else float(ceiling), ceiling is not None,
        walls[0], _f64(walls[1]), ray_groups(None, r), ray_fan(None), dist, tag,
    )  # fmt: skip
    return dist, tag


@njit()
def _box_sdf(q0: float, q1: float, q2: float) -> float:
    """Signed distance from per-axis excess ``q``: ``|max(q, 0)| + min(max_i q_i, 0)``."""
    a, b, c = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    return math.sqrt(a * a + b * b + c * c) + min(max(max(q0, q1), q2), 0.0)


@njit(inline=True)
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
            ex, ey = px - cyl[i, k, 0], py - cyl[i, k, 1]
            half = 0.5 * cyl[i, k, 3]
            q0 = math.sqrt(ex * ex + ey * ey) - cyl[i, k, 2]  # hypot without its scaling
            q1 = abs(pz - ground - half) - half
            a, b = max(q0, 0.0), max(q1, 0.0)
            best = min(best, math.sqrt(a * a + b * b) + min(max(q0, q1), 0.0))
    for k in range(box.shape[1]):
        if box_mask[i, k]:
            q0, q1, q2 = box_excess(px, py, pz, box[i, k])
            best = min(best, _box_sdf(q0, q1, q2))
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
    box = oriented_boxes(box)
    points = _f64(points)
    out = np.empty(points.shape[0])
    _clearance_serial(
        points, float(ground), _f64(cyl), np.ascontiguousarray(cyl_mask, dtype=np.bool_),
        _f64(box), np.ascontiguousarray(box_mask, dtype=np.bool_), _f64(sph),
        np.ascontiguousarray(sph_mask, dtype=np.bool_), out,
    )  # fmt: skip
    return out


__all__ = [
    "WALLS_BOX",
    "WALLS_CYLINDER",
    "WALLS_NONE",
    "cast_rays",
    "obstacle_clearance",
    "ray_fan",
    "ray_groups",
]
