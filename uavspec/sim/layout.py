"""Obstacle layouts: the spec's fixed obstacles plus random trees, for N envs at once.

Trees are vertical cylinders placed by batched rejection sampling: tree slot ``j`` draws
:data:`CANDIDATES` candidates for every env at once and keeps each env's first candidate that
satisfies every constraint; an env where none does leaves the slot empty (masked out). So an
env may hold fewer trees than it drew when the region is crowded; the draws per call are fixed,
which keeps layouts reproducible from the generator's state alone.

With the ``numba`` backend (:mod:`uavspec.sim._jit`) the same candidates are drawn in one
generator call (the same numbers in the same order: ``uniform(a, b)`` is ``a + (b - a) u``) and
the slot-by-slot accept/reject runs compiled (:mod:`uavspec.sim._layout_kernel`); the layouts
are bit-identical to the numpy reference's.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from uavspec.sim import _jit, _layout_kernel
from uavspec.sim.types import BOX_WIDTH, ObstacleArrays, box_frame
from uavspec.spec.distributions import is_random, largest
from uavspec.spec.scenario import (
    BoxObstacle,
    CylinderObstacle,
    Obstacles,
    SphereObstacle,
    World,
)

CANDIDATES = 64
"""Candidate positions drawn per tree slot and env before the slot is given up."""

_FAR = 1e9  # m, where empty tree slots sit while the layout is drawn


def _box_row(o: BoxObstacle) -> tuple[float, ...]:
    """(centre, half extents, cos yaw, sin yaw); with a random yaw, the axis-aligned square
    that holds the box at every yaw (half side: the half diagonal of its footprint)."""
    hx, hy, hz = (0.5 * largest(s) for s in o.size)
    if is_random(o.yaw_deg):
        reach = float(np.hypot(hx, hy))
        return (*o.center, reach, reach, hz, 1.0, 0.0)
    yaw = np.deg2rad(float(o.yaw_deg))  # type: ignore[arg-type]
    return (*o.center, hx, hy, hz, float(np.cos(yaw)), float(np.sin(yaw)))


def _fixed(cfg: Obstacles, n: int) -> ObstacleArrays:
    """The fixed obstacles, the same in each of ``n`` envs; a size given as a distribution at
    its largest value, a box with a random yaw as the square that holds it at every yaw (trees
    keep their spacing from that; the simulator then sets each env's drawn size and yaw)."""
    fixed = cfg.fixed
    cyl = [
        (*o.position, largest(o.radius), largest(o.height))
        for o in fixed
        if isinstance(o, CylinderObstacle)
    ]
    box = [_box_row(o) for o in fixed if isinstance(o, BoxObstacle)]
    sph = [(*o.center, largest(o.radius)) for o in fixed if isinstance(o, SphereObstacle)]  # fmt: skip

    def tile(rows: Sequence[tuple[float, ...]], width: int) -> tuple[np.ndarray, np.ndarray]:
        arr = np.asarray(rows, dtype=np.float64).reshape(1, len(rows), width)
        return np.repeat(arr, n, axis=0), np.ones((n, len(rows)), dtype=bool)

    return ObstacleArrays(*tile(cyl, 4), *tile(box, BOX_WIDTH), *tile(sph, 4))


def _footprint_gap(
    x: np.ndarray, y: np.ndarray, r: np.ndarray, fixed: ObstacleArrays
) -> np.ndarray:
    """(N, M) smallest horizontal gap [m] between candidate trunks (N, M) and the fixed
    obstacles' footprints (cylinder discs, box rectangles at their yaw, sphere discs); inf if
    none."""
    gap = np.full(x.shape, np.inf)
    c = fixed.cylinders[:1]  # the same in every env
    if c.shape[1]:
        d = np.hypot(x[..., None] - c[..., 0], y[..., None] - c[..., 1]) - c[..., 2]
        gap = np.minimum(gap, d.min(axis=-1) - r)
    b = fixed.boxes[:1]
    if b.shape[1]:
        lx, ly = box_frame(x[..., None] - b[..., 0], y[..., None] - b[..., 1], b)
        qx = np.maximum(np.abs(lx) - b[..., 3], 0.0)
        qy = np.maximum(np.abs(ly) - b[..., 4], 0.0)
        gap = np.minimum(gap, np.hypot(qx, qy).min(axis=-1) - r)
    s = fixed.spheres[:1]
    if s.shape[1]:
        d = np.hypot(x[..., None] - s[..., 0], y[..., None] - s[..., 1]) - s[..., 3]
        gap = np.minimum(gap, d.min(axis=-1) - r)
    return gap


def _region(cfg: Obstacles, world: World) -> tuple[tuple[float, float], tuple[float, float]]:
    """The x and y ranges [m] tree axes are drawn from (default: the world box or its square)."""
    if world.shape == "cylinder":
        cx, cy, rad = world.center[0], world.center[1], world.radius
        default_x, default_y = (cx - rad, cx + rad), (cy - rad, cy + rad)
    else:
        default_x, default_y = world.x, world.y
    return cfg.region_x or default_x, cfg.region_y or default_y


def _in_disc(cfg: Obstacles, world: World) -> bool:
    """Whether tree axes are drawn uniform in the world's disc (no region given)."""
    return world.shape == "cylinder" and cfg.region_x is None and cfg.region_y is None


def _draw_xy(
    cfg: Obstacles, world: World, shape: tuple[int, int], rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Candidate trunk axes, uniform in the region (default: the world box or disc)."""
    if _in_disc(cfg, world):
        rho = world.radius * np.sqrt(rng.random(shape))
        phi = rng.uniform(0.0, 2.0 * np.pi, shape)
        return world.center[0] + rho * np.cos(phi), world.center[1] + rho * np.sin(phi)
    rx, ry = _region(cfg, world)
    return rng.uniform(rx[0], rx[1], shape), rng.uniform(ry[0], ry[1], shape)


def _scaled(u: np.ndarray, bounds: tuple[float, float]) -> np.ndarray:
    """``a + (b - a) u``: what ``Generator.uniform(a, b)`` computes from its uniform draw."""
    return bounds[0] + (bounds[1] - bounds[0]) * u


def _inside(x: np.ndarray, y: np.ndarray, r: np.ndarray, world: World) -> np.ndarray:
    """Whether a whole trunk of radius ``r`` lies inside the world's walls."""
    if world.shape == "box":
        return (
            (x - r >= world.x[0])
            & (x + r <= world.x[1])
            & (y - r >= world.y[0])
            & (y + r <= world.y[1])
        )
    return np.hypot(x - world.center[0], y - world.center[1]) + r <= world.radius


def _random_trees(
    cfg: Obstacles,
    world: World,
    n: int,
    rng: np.random.Generator,
    keep_out: np.ndarray,
    fixed: ObstacleArrays,
) -> tuple[np.ndarray, np.ndarray]:
    """(n, K, 4) trees and (n, K) mask, K = the largest count; see the module docstring."""
    lo, hi = cfg.count_range
    count = rng.integers(lo, hi, endpoint=True, size=n)
    if _jit.backend() == "numba":
        return _random_trees_compiled(cfg, world, count, rng, keep_out, fixed)
    trees = np.zeros((n, hi, 4))
    trees[..., 0:2] = _FAR  # an empty slot is far from every candidate
    rows = np.arange(n)
    kx, ky = keep_out[..., 0:1], keep_out[..., 1:2]  # (n, P, 1)
    for j in range(hi):
        shape = (n, CANDIDATES)
        x, y = _draw_xy(cfg, world, shape, rng)
        r = rng.uniform(cfg.radius[0], cfg.radius[1], shape)
        h = rng.uniform(cfg.height[0], cfg.height[1], shape)
        ok = _inside(x, y, r, world) & (_footprint_gap(x, y, r, fixed) >= cfg.min_spacing)
        # squared centre distances (n, others, M) against the reach each constraint needs
        placed = trees[:, :j, :, None]
        d2 = (x[:, None] - placed[:, :, 0]) ** 2 + (y[:, None] - placed[:, :, 1]) ** 2
        ok &= np.all(d2 >= (cfg.min_spacing + placed[:, :, 2] + r[:, None]) ** 2, axis=1)
        d2 = (x[:, None] - kx) ** 2 + (y[:, None] - ky) ** 2
        ok &= np.all(d2 >= (cfg.keep_out + r[:, None]) ** 2, axis=1)
        first = np.argmax(ok, axis=1)
        placed_now = ok[rows, first] & (j < count)
        pick = np.stack([x[rows, first], y[rows, first], r[rows, first], h[rows, first]], 1)
        trees[placed_now, j] = pick[placed_now]
    mask = trees[..., 0] != _FAR
    trees[~mask] = 0.0
    return trees, mask


def _random_trees_compiled(
    cfg: Obstacles,
    world: World,
    count: np.ndarray,
    rng: np.random.Generator,
    keep_out: np.ndarray,
    fixed: ObstacleArrays,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_random_trees` after the count draw: every slot's candidates (x, y, radius,
    height; (K, n, M) each) in one generator call (or, in a box world without fixed
    obstacles, only those read, :func:`_layout_kernel.place_trees_drawn`), the constraints that ignore earlier trees in
    numpy where they need more than comparisons, the slot-by-slot accept/reject in
    :func:`_layout_kernel.place_trees`."""
    shape = (cfg.count_range[1], 4, count.shape[0], CANDIDATES)
    rx, ry = _region(cfg, world)
    walls = (world.x, world.y) if world.shape == "box" else ((0.0, 0.0), (0.0, 0.0))
    bounds = np.array([rx, ry, cfg.radius, cfg.height, *walls], dtype=np.float64)
    n_fixed = fixed.cylinders.shape[1] + fixed.boxes.shape[1] + fixed.spheres.shape[1]
    if world.shape == "box" and not n_fixed:  # walls checked in the kernel
        # the same draws generated as read, the unread ones skipped (a PCG64 generator)
        drawn = _layout_kernel.place_trees_drawn(
            rng, shape, bounds, count, keep_out, cfg.min_spacing, cfg.keep_out
        )
        if drawn is not None:
            return drawn
    u = rng.random(shape)
    args = (u, bounds, count, keep_out, cfg.min_spacing, cfg.keep_out)
    if world.shape == "box" and not n_fixed:
        return _layout_kernel.place_trees(*args)
    if _in_disc(cfg, world):
        rho = world.radius * np.sqrt(u[:, 0])
        phi = 2.0 * np.pi * u[:, 1]  # uniform(0, 2 pi): 0 + 2 pi u
        x, y = world.center[0] + rho * np.cos(phi), world.center[1] + rho * np.sin(phi)
    else:
        x, y = _scaled(u[:, 0], rx), _scaled(u[:, 1], ry)
    r = _scaled(u[:, 2], cfg.radius)
    ok = _inside(x, y, r, world)
    if n_fixed:
        ok &= _footprint_gap(x, y, r, fixed) >= cfg.min_spacing
    return _layout_kernel.place_trees(*args, given=(x, y, ok))


def sample_obstacles(
    cfg: Obstacles,
    world: World,
    n: int,
    rng: np.random.Generator,
    keep_out_points: np.ndarray,
) -> ObstacleArrays:
    """The fixed obstacles plus random trees for ``n`` envs.

    Each env draws a tree count uniform in ``cfg.count_range``; each tree a radius and height
    uniform in their ranges and an axis uniform in ``region_x`` x ``region_y`` (default: the world
    box, or its disc). Accepted trees lie wholly inside the world's walls, keep at least
    ``min_spacing`` [m] between trunk surfaces (other trees and the fixed obstacles' horizontal
    footprints) and keep their surface at least ``keep_out`` [m] horizontally from each of the
    env's ``keep_out_points`` (N, P, 3) (spawns, the target). A tree with no valid candidate is
    masked out (see the module docstring), so ``cylinder_mask`` may hold fewer than drawn.

    With ``cfg.layout_seed`` set, the random part is a fixed layout: drawn from
    ``np.random.default_rng(layout_seed)`` alone, without keep-out points, and tiled to every
    env, so that a layout seed gives the same trees whatever the env seed, the number of envs or
    the episode; ``rng`` is then not used, and the caller redraws spawns and targets that come
    within ``keep_out`` of a tree (:meth:`uavspec.envs.core.BatchedSim.reset`).

    Fixed cylinders come first in ``cylinders``, trees after them, padded to the largest count.
    """
    keep_out = np.asarray(keep_out_points, dtype=np.float64).reshape(n, -1, 3)
    fixed = _fixed(cfg, n)
    if cfg.count_range[1] == 0:
        trees, mask = np.zeros((n, 0, 4)), np.zeros((n, 0), dtype=bool)
    elif cfg.layout_seed is not None:
        seeded = np.random.default_rng(cfg.layout_seed)
        trees, mask = _random_trees(cfg, world, 1, seeded, keep_out[:1, :0], fixed)
        trees, mask = np.repeat(trees, n, axis=0), np.repeat(mask, n, axis=0)
    else:
        trees, mask = _random_trees(cfg, world, n, rng, keep_out, fixed)
    return ObstacleArrays(
        cylinders=np.concatenate([fixed.cylinders, trees], axis=1),
        cylinder_mask=np.concatenate([fixed.cylinder_mask, mask], axis=1),
        boxes=fixed.boxes,
        box_mask=fixed.box_mask,
        spheres=fixed.spheres,
        sphere_mask=fixed.sphere_mask,
    )


__all__ = ["CANDIDATES", "sample_obstacles"]
