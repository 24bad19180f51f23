"""Batched ray casts and clearances against the ground, obstacles, the target and the world.

All geometry is float64, world frame (x east, y north, z up), metres. Shapes lead with N.
Cylinders stand on the ground plane ``z = ground`` and reach ``ground + height``.

A ray ``p(t) = o + t d`` with unit ``d`` hits a solid at the smallest ``t >= 0`` inside it; a ray
that starts inside a solid hits it at ``t = 0``. Finite cylinders and boxes use the slab method:
the ray is inside the solid on the intersection of per-axis intervals (a disc and a height band
for cylinders, three slabs for boxes), and it hits at the start of that intersection. A box
may be turned about the vertical (its yaw): its tests run in its own frame, the point or ray
turned by ``-yaw`` about its centre (a box at yaw 0 is tested exactly as an axis-aligned one).

Backends (:mod:`uavspec.sim._jit`): :func:`cast_rays` and :func:`obstacle_clearance` run the
compiled kernels of :mod:`uavspec.sim._geometry_kernel` by default (per env and per ray, the
same tests to rounding); with the ``numpy`` backend they run the batched numpy code below, the
readable reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uavspec.sim import _geometry_kernel, _jit
from uavspec.sim.types import ObstacleArrays, SceneInfo, box_frame, oriented_boxes

TAG_NONE = 0
TAG_GROUND = 1
TAG_OBSTACLE = 2
TAG_TARGET = 3
TAG_BOUNDARY = 4
TAG_AGENT = 5
TAG_NAMES: tuple[str, ...] = ("none", "ground", "obstacle", "target", "boundary", "agent")
"""Names of the tag codes returned by :func:`cast_rays`, indexed by code (``agent``: another
agent of a game, cast by the ray sensor with :func:`sphere_distances`)."""

_EPS = 1e-12


@dataclass(frozen=True)
class Walls:
    """The vertical walls of the world: a box ``x`` by ``y`` or a cylinder around ``center``."""

    shape: str  # "box" or "cylinder"
    x: tuple[float, float] = (0.0, 0.0)  # m (box)
    y: tuple[float, float] = (0.0, 0.0)  # m (box)
    center: tuple[float, float] = (0.0, 0.0)  # m (cylinder)
    radius: float = 0.0  # m (cylinder)

    @staticmethod
    def from_scene(scene: SceneInfo) -> Walls:
        return Walls(
            scene.world_shape, scene.world_x, scene.world_y, scene.world_center, scene.world_radius
        )

    def shrunk(self, margin: float) -> Walls:
        """The walls moved inwards by ``margin`` [m] (a sphere cast of that radius)."""
        if margin == 0:
            return self
        return Walls(
            self.shape,
            (self.x[0] + margin, self.x[1] - margin),
            (self.y[0] + margin, self.y[1] - margin),
            self.center,
            max(self.radius - margin, 0.0),
        )

    def kernel_code(self) -> tuple[int, np.ndarray]:
        """``(WALLS_* code, parameters)`` as the compiled ray cast reads them."""
        if self.shape == "box":
            return _geometry_kernel.WALLS_BOX, np.array([*self.x, *self.y], dtype=np.float64)
        return _geometry_kernel.WALLS_CYLINDER, np.array(
            [*self.center, self.radius, 0.0], dtype=np.float64
        )


def _arrays(obstacles: ObstacleArrays) -> tuple[np.ndarray, ...]:
    o = obstacles
    boxes = oriented_boxes(o.boxes)
    return (o.cylinders, o.cylinder_mask, boxes, o.box_mask, o.spheres, o.sphere_mask)


def _nonzero(d: np.ndarray) -> np.ndarray:
    """``d`` with components smaller than 1e-12 pushed to ±1e-12 (safe to divide by)."""
    return np.copysign(np.maximum(np.abs(d), _EPS), d)


def _plane_t(oz: np.ndarray, dz: np.ndarray, height: float, below: bool) -> np.ndarray:
    """(N, R) distance to the plane ``z = height`` for the solid half-space below it (ground)
    or above it (ceiling); 0 when the origin is already in that half-space, inf if never."""
    gap = height - oz[:, None]  # (N, 1)
    toward = dz < 0 if below else dz > 0
    t = np.where(toward, gap / _nonzero(dz), np.inf)
    inside = oz <= height if below else oz >= height
    return np.where(inside[:, None], 0.0, t)


def _walls_t(origins: np.ndarray, directions: np.ndarray, walls: Walls) -> np.ndarray:
    """(N, R) distance at which each ray leaves the world through a wall; 0 if already out."""
    ox, oy = origins[:, 0:1], origins[:, 1:2]
    dx, dy = directions[..., 0], directions[..., 1]
    if walls.shape == "box":
        (x0, x1), (y0, y1) = walls.x, walls.y
        dx, dy = _nonzero(dx), _nonzero(dy)
        t = np.minimum(
            np.maximum((x0 - ox) / dx, (x1 - ox) / dx), np.maximum((y0 - oy) / dy, (y1 - oy) / dy)
        )
        outside = (ox < x0) | (ox > x1) | (oy < y0) | (oy > y1)
        return np.where(outside, 0.0, t)
    rx, ry = ox - walls.center[0], oy - walls.center[1]
    a = dx * dx + dy * dy
    b = rx * dx + ry * dy
    c = rx * rx + ry * ry - walls.radius**2  # (N, 1)
    t = (-b + np.sqrt(np.maximum(b * b - a * c, 0.0))) / np.maximum(a, _EPS)
    t = np.where(a < _EPS, np.inf, t)
    return np.where(c > 0, 0.0, t)


def _sphere_t(o: np.ndarray, d: np.ndarray, center: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """(N, R) hit distance of rays ``d`` (N, R, 3) from ``o`` (N, 3) on one sphere per env.

    ``t = -b - sqrt(b^2 - c)`` with ``b = d.(o - center)``, ``c = |o - center|^2 - radius^2``.
    """
    oc = o - center
    b = np.einsum("nrk,nk->nr", d, oc)
    c = np.einsum("nk,nk->n", oc, oc) - radius * radius
    disc = b * b - c[:, None]
    sq = np.sqrt(np.maximum(disc, 0.0))
    hit = (disc >= 0) & (sq - b >= 0)
    return np.where(hit, np.maximum(-b - sq, 0.0), np.inf)


def sphere_distances(
    origins: np.ndarray,
    directions: np.ndarray,
    centers: np.ndarray,
    radius: float,
    skip: np.ndarray | None = None,
) -> np.ndarray:
    """(N, R) distance [m] along rays ``directions`` (N, R, 3) from ``origins`` (N, 3) to the
    nearest of S spheres of ``radius`` [m] per env, ``centers`` (N, S, 3), leaving out those
    where ``skip`` (N, S) holds; ``inf`` where none is hit, 0 from inside one (the sphere
    equation of :func:`cast_rays`)."""
    origins = np.asarray(origins, dtype=np.float64)
    directions = np.asarray(directions, dtype=np.float64)
    best = np.full(directions.shape[:2], np.inf)
    r = np.full(origins.shape[0], float(radius))
    for k in range(centers.shape[1]):
        t = _sphere_t(origins, directions, centers[:, k], r)
        if skip is not None:
            t = np.where(skip[:, k, None], np.inf, t)
        np.minimum(best, t, out=best)
    return best


class _Rays:
    """N x R rays and the nearest obstacle hit found so far for each."""

    def __init__(self, origins: np.ndarray, directions: np.ndarray) -> None:
        self.o = origins
        self.d = directions
        self.best = np.full(directions.shape[:2], np.inf)

    def record(self, flat: np.ndarray, t: np.ndarray, hit: np.ndarray) -> None:
        """Keep the smaller of ``t`` and the best so far at flat (N*R) ray indices ``flat``."""
        np.minimum.at(self.best.reshape(-1), flat[hit], t[hit])


def _candidates(near: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(env, ray, obstacle, flat ray index) of the true entries of ``near`` (N, R, K)."""
    flat = np.flatnonzero(near)
    ray_flat, k = np.divmod(flat, near.shape[2])
    env, ray = np.divmod(ray_flat, near.shape[1])
    return env, ray, k, ray_flat


def _cast_cylinders(rays: _Rays, cyl: np.ndarray, live: np.ndarray, ground: float) -> None:
    """Vertical cylinders (N, C, 4) = (x, y, radius, height) standing on ``z = ground``.

    Inside the disc for ``t`` between the roots of ``a t^2 + 2 b t + c`` (``a = dx^2 + dy^2``,
    ``b = (o - axis).d``, ``c = |o - axis|^2 - r^2``), inside the height band between the
    planes ``z = ground`` and ``z = ground + height``; the hit is where both intervals start.
    Only rays whose horizontal line passes within ``r`` of the axis are examined further.
    """
    rel = rays.o[:, 0:2, None] - np.moveaxis(cyl[..., 0:2], 2, 1)  # (N, 2, C) origin - axis
    dxy = rays.d[..., 0:2]
    a = np.einsum("nrk,nrk->nr", dxy, dxy)
    inv = 1.0 / np.sqrt(np.maximum(a, _EPS))
    normal = np.stack([rays.d[..., 1] * inv, rays.d[..., 0] * -inv], axis=2)  # (N, R, 2)
    perp = np.matmul(normal, rel)  # (N, R, C) signed distance of the axis from the ray's line
    radius = np.where(live, cyl[..., 2], -1.0)  # a dead cylinder is never near
    env, ray, k, flat = _candidates(np.abs(perp) <= radius[:, None, :])
    rx, ry, dd = rel[env, 0, k], rel[env, 1, k], rays.d[env, ray]
    aa = np.maximum(a[env, ray], _EPS)
    bb = rx * dd[:, 0] + ry * dd[:, 1]
    disc = bb * bb - aa * (rx * rx + ry * ry - cyl[env, k, 2] ** 2)
    sq = np.sqrt(np.maximum(disc, 0.0))
    oz, dz = rays.o[env, 2], _nonzero(dd[:, 2])
    za = (ground - oz) / dz
    zb = (ground + cyl[env, k, 3] - oz) / dz
    entry = np.maximum(np.maximum((-bb - sq) / aa, np.minimum(za, zb)), 0.0)
    leave = np.minimum((sq - bb) / aa, np.maximum(za, zb))
    rays.record(flat, entry, (disc >= 0) & (leave >= entry))


def _cast_spheres(rays: _Rays, sph: np.ndarray, live: np.ndarray) -> None:
    """Spheres (N, S, 4) = (centre, radius): ``t = -b - sqrt(b^2 - c)``, see :func:`_sphere_t`."""
    oc = rays.o[:, :, None] - np.moveaxis(sph[..., 0:3], 2, 1)  # (N, 3, S)
    c = np.where(live, np.einsum("nks,nks->ns", oc, oc) - sph[..., 3] ** 2, np.inf)
    b = np.matmul(rays.d, oc)  # (N, R, S)
    disc = b * b - c[:, None, :]
    env, ray, k, flat = _candidates(disc >= 0)
    bb, sq = b[env, ray, k], np.sqrt(disc[env, ray, k])
    rays.record(flat, np.maximum(-bb - sq, 0.0), sq - bb >= 0)


def _cast_boxes(rays: _Rays, box: np.ndarray, live: np.ndarray) -> None:
    """Boxes (N, B, 8) = (centre, half extents, cos yaw, sin yaw), slab method in the box's
    frame (origin and direction turned by ``-yaw`` about its centre; left as they are at yaw 0):
    inside the box for ``t`` in the intersection of the three slabs ``|o_i + t d_i - c_i| <=
    h_i``. Only rays that meet the box's bounding sphere are examined further."""
    oc = rays.o[:, :, None] - np.moveaxis(box[..., 0:3], 2, 1)  # (N, 3, B)
    bound = np.einsum("nbk,nbk->nb", box[..., 3:6], box[..., 3:6])  # bounding radius^2
    c = np.where(live, np.einsum("nks,nks->ns", oc, oc) - bound, np.inf)
    b = np.matmul(rays.d, oc)  # (N, R, B)
    env, ray, k, flat = _candidates(b * b >= c[:, None, :])
    bk, d = box[env, k], rays.d[env, ray]
    rel = bk[:, 0:3] - rays.o[env]
    turned = ((bk[:, 6] != 1.0) | (bk[:, 7] != 0.0))[:, None]
    rel = np.where(turned, np.stack([*box_frame(rel[:, 0], rel[:, 1], bk), rel[:, 2]], 1), rel)
    d = np.where(turned, np.stack([*box_frame(d[:, 0], d[:, 1], bk), d[:, 2]], 1), d)
    d = _nonzero(d)
    lo, hi = (rel - bk[:, 3:6]) / d, (rel + bk[:, 3:6]) / d
    entry = np.maximum(np.minimum(lo, hi).max(axis=1), 0.0)
    leave = np.maximum(lo, hi).min(axis=1)
    rays.record(flat, entry, leave >= entry)


def _box_excess(p: np.ndarray, box: np.ndarray) -> np.ndarray:
    """(..., 3) per-axis excess ``|p' | - h`` of points (..., 3) over boxes (..., 8), ``p'``
    the point in the box's frame (see :func:`~uavspec.sim.types.box_frame`)."""
    e = p - box[..., 0:3]
    x, y = box_frame(e[..., 0], e[..., 1], box)
    return np.abs(np.stack([x, y, e[..., 2]], axis=-1)) - box[..., 3:6]


def _obstacles_t(
    origins: np.ndarray,
    directions: np.ndarray,
    max_length: float,
    ground: float,
    obstacles: ObstacleArrays,
) -> np.ndarray:
    """(N, R) nearest obstacle hit. Obstacles that are masked out, or farther from the origin
    than ``max_length`` (``gap``, a lower bound on any hit), are not live: no ray examines them."""
    rays = _Rays(origins, directions)
    o = origins[:, None, :]
    if obstacles.cylinders.shape[1]:
        cyl = obstacles.cylinders
        rho = np.hypot(o[..., 0] - cyl[..., 0], o[..., 1] - cyl[..., 1]) - cyl[..., 2]
        above = o[..., 2] - ground - cyl[..., 3]
        gap = np.hypot(np.maximum(rho, 0.0), np.maximum(above, 0.0))
        _cast_cylinders(rays, cyl, obstacles.cylinder_mask & (gap <= max_length), ground)
    if obstacles.boxes.shape[1]:
        box = oriented_boxes(obstacles.boxes)
        q = np.maximum(_box_excess(o, box), 0.0)
        gap = np.sqrt(np.einsum("nbk,nbk->nb", q, q))
        _cast_boxes(rays, box, obstacles.box_mask & (gap <= max_length))
    if obstacles.spheres.shape[1]:
        sph = obstacles.spheres
        gap = np.linalg.norm(o - sph[..., 0:3], axis=2) - sph[..., 3]
        _cast_spheres(rays, sph, obstacles.sphere_mask & (gap <= max_length))
    return rays.best


def cast_rays(
    origins: np.ndarray,
    directions: np.ndarray,
    max_length: float,
    ground: float,
    obstacles: ObstacleArrays,
    target: np.ndarray,
    target_radius: float,
    *,
    ceiling: float | None = None,
    walls: Walls | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Cast R rays from each of N origins; the nearest hit wins.

    Args:
        origins: (N, 3) ray origins [m].
        directions: (N, R, 3) unit direction vectors, world frame.
        max_length: ray length [m]; hits beyond it are misses.
        ground: height of the ground plane [m] (the solid half-space below it).
        obstacles: cylinders (side and top cap), boxes and spheres; masked ones are skipped.
        target: (N, 3) target centres [m], a sphere of ``target_radius`` [m].
        ceiling: absolute height [m] of the ceiling plane (tag boundary); None: no ceiling.
        walls: the world's vertical walls (tag boundary), hit from inside; None: no walls.

    Returns:
        distance (N, R) float64 [m], ``max_length`` where nothing is hit, and tag (N, R) int8,
        one of ``TAG_NONE``, ``TAG_GROUND``, ``TAG_OBSTACLE``, ``TAG_TARGET``, ``TAG_BOUNDARY``.
        Ties go to the lower tag code. A ray starting inside a solid hits it at distance 0.
    """
    if _jit.backend() == "numba":
        return _geometry_kernel.cast_rays(
            origins,
            directions,
            max_length,
            ground,
            _arrays(obstacles),  # type: ignore[arg-type]
            np.asarray(target, dtype=np.float64),
            target_radius,
            ceiling,
            (_geometry_kernel.WALLS_NONE, np.zeros(4)) if walls is None else walls.kernel_code(),
        )
    origins = np.asarray(origins, dtype=np.float64)
    directions = np.asarray(directions, dtype=np.float64)
    n, r = directions.shape[:2]
    dz = directions[..., 2]
    target = np.asarray(target, dtype=np.float64)
    dist = _plane_t(origins[:, 2], dz, ground, below=True)
    tag = np.full((n, r), TAG_GROUND, dtype=np.int8)
    hits = [
        (TAG_OBSTACLE, _obstacles_t(origins, directions, max_length, ground, obstacles)),
        (TAG_TARGET, _sphere_t(origins, directions, target, np.full(n, float(target_radius)))),
    ]
    if ceiling is not None:
        hits.append((TAG_BOUNDARY, _plane_t(origins[:, 2], dz, ceiling, below=False)))
    if walls is not None:
        hits.append((TAG_BOUNDARY, _walls_t(origins, directions, walls)))
    for code, t in hits:
        tag[t < dist] = code
        np.minimum(dist, t, out=dist)
    miss = dist > max_length
    dist[miss] = max_length
    tag[miss] = TAG_NONE
    return dist, tag


def obstacle_clearance(
    points: np.ndarray, obstacles: ObstacleArrays, ground: float = 0.0
) -> np.ndarray:
    """(N,) signed distance [m] from each point to its env's nearest obstacle surface.

    Negative inside a solid, ``+inf`` when the env has no real obstacle. Exact signed distance
    functions: sphere ``|p - c| - r``; box ``|max(q, 0)| + min(max_i q_i, 0)`` with
    ``q = |R(-yaw) (p - c)| - h``; capped cylinder on ``[ground, ground + height]`` the same with
    ``q = (|p_xy - axis| - r, |z - z_mid| - height / 2)``. ``ground`` [m] is the ground height
    the cylinders stand on.
    """
    if not (obstacles.cylinders.shape[1] or obstacles.boxes.shape[1] or obstacles.spheres.shape[1]):
        return np.full(np.shape(points)[0], np.inf)  # an open field
    if _jit.backend() == "numba":
        return _geometry_kernel.obstacle_clearance(points, _arrays(obstacles), ground)  # type: ignore[arg-type]
    p = np.asarray(points, dtype=np.float64)[:, None, :]
    best = np.full(p.shape[0], np.inf)
    cyl = obstacles.cylinders
    if cyl.shape[1]:
        half = 0.5 * cyl[..., 3]
        q = np.stack(
            [
                np.hypot(p[..., 0] - cyl[..., 0], p[..., 1] - cyl[..., 1]) - cyl[..., 2],
                np.abs(p[..., 2] - ground - half) - half,
            ],
            axis=-1,
        )
        best = np.minimum(best, _masked_min(_box_sdf(q), obstacles.cylinder_mask))
    box = oriented_boxes(obstacles.boxes)
    if box.shape[1]:
        q = _box_excess(p, box)
        best = np.minimum(best, _masked_min(_box_sdf(q), obstacles.box_mask))
    sph = obstacles.spheres
    if sph.shape[1]:
        d = np.linalg.norm(p - sph[..., 0:3], axis=2) - sph[..., 3]
        best = np.minimum(best, _masked_min(d, obstacles.sphere_mask))
    return best


def _box_sdf(q: np.ndarray) -> np.ndarray:
    """Signed distance from per-axis excess ``q`` (..., k): outside norm plus inside max."""
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    return outside + np.minimum(q.max(axis=-1), 0.0)


def _masked_min(values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    return np.where(mask, values, np.inf).min(axis=1)


__all__ = [
    "TAG_AGENT",
    "TAG_BOUNDARY",
    "TAG_GROUND",
    "TAG_NAMES",
    "TAG_NONE",
    "TAG_OBSTACLE",
    "TAG_TARGET",
    "Walls",
    "cast_rays",
    "obstacle_clearance",
    "sphere_distances",
]
