"""Placing an episode's scene: obstacle arrays of fixed widths, drawn sizes of the fixed
obstacles, and spawns or targets moved clear of the obstacles. Shared by the one-agent
simulator and the multi-agent world (the same draws in the same order)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from uavspec.sim.geometry import obstacle_clearance
from uavspec.sim.spawn import Parameters, sample_spawn
from uavspec.sim.types import ObstacleArrays
from uavspec.spec.scenario import FixedSpawn, SpawnDistribution, World

SPAWN_RETRIES = 32
"""How often a spawn or target too close to an obstacle is redrawn before it is kept."""

OBSTACLE_FIELDS = ("cylinders", "cylinder_mask", "boxes", "box_mask", "spheres", "sphere_mask")


def fixed_sizes(obstacle: Any) -> list[tuple[str, Any]]:
    """A fixed obstacle's size fields, ``(name, number or distribution)``: a cylinder's radius
    and height, a sphere's radius, a box's three edge lengths (``size.0`` .. ``size.2``; its
    ``yaw_deg``, also per env, is not a size)."""
    if obstacle.kind == "box":
        return [(f"size.{k}", v) for k, v in enumerate(obstacle.size)]
    if obstacle.kind == "cylinder":
        return [("radius", obstacle.radius), ("height", obstacle.height)]
    return [("radius", obstacle.radius)]


def padded_obstacles(arrays: ObstacleArrays, widths: tuple[int, int, int]) -> ObstacleArrays:
    """Pad (or keep) obstacle arrays to fixed widths so per-env rows can be replaced in place."""

    def pad(values: np.ndarray, mask: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
        n, k = mask.shape
        if k > width:
            raise ValueError(f"layout produced {k} obstacles, more than the {width} planned")
        out = np.zeros((n, width, values.shape[2]))
        out_mask = np.zeros((n, width), dtype=bool)
        out[:, :k], out_mask[:, :k] = values, mask
        return out, out_mask

    c, cm = pad(arrays.cylinders, arrays.cylinder_mask, widths[0])
    b, bm = pad(arrays.boxes, arrays.box_mask, widths[1])
    s, sm = pad(arrays.spheres, arrays.sphere_mask, widths[2])
    return ObstacleArrays(c, cm, b, bm, s, sm)


def size_fixed_obstacles(
    layout: ObstacleArrays,
    fixed: Sequence[Any],
    values: Mapping[str, np.ndarray],
    random: Sequence[str],
    mask: np.ndarray,
) -> None:
    """Give the ``fixed`` obstacles of ``layout`` (the envs of ``mask``, laid out at their
    largest sizes) each env's drawn sizes and boxes' yaw from ``values`` (dotted path -> (N,)),
    in place; nothing when none of them is among the ``random`` paths."""
    if not any(p.startswith("scenario.obstacles.fixed.") for p in random):
        return
    seen = {"cylinder": 0, "box": 0, "sphere": 0}
    arrays = {"cylinder": layout.cylinders, "box": layout.boxes, "sphere": layout.spheres}
    for i, obstacle in enumerate(fixed):
        j = seen[obstacle.kind]
        seen[obstacle.kind] += 1
        for col, (name, _) in enumerate(fixed_sizes(obstacle), start=3):
            drawn = values[f"scenario.obstacles.fixed.{i}.{name}"][mask]
            if obstacle.kind == "cylinder":  # (x, y, radius, height)
                arrays["cylinder"][:, j, col - 1] = drawn
            elif obstacle.kind == "box":  # (cx, cy, cz, half sizes, cos yaw, sin yaw)
                arrays["box"][:, j, col] = 0.5 * drawn
            else:  # (cx, cy, cz, radius)
                arrays["sphere"][:, j, col] = drawn
        if obstacle.kind == "box":
            yaw = np.deg2rad(values[f"scenario.obstacles.fixed.{i}.yaw_deg"][mask])
            arrays["box"][:, j, 6], arrays["box"][:, j, 7] = np.cos(yaw), np.sin(yaw)


def clear_of_obstacles(
    points: np.ndarray,
    spawn: SpawnDistribution,
    layout: ObstacleArrays,
    gap: float,
    world: World,
    ground: float,
    rng: np.random.Generator,
    parameters: Parameters | None = None,
) -> np.ndarray:
    """Redraw the ``points`` (spawns or targets) that lie within ``gap`` [m] of an obstacle's
    surface. Random tree layouts keep ``keep_out`` from them already; this is for fixed
    layouts (``layout_seed``), whose trees do not move for each episode's draw, so that both
    mean the same. A fixed spawn is left where it is. ``parameters``: the points' values of
    the scenario parameters the spawn reads (:func:`~uavspec.sim.spawn.sample_spawn`)."""
    for _ in range(SPAWN_RETRIES):
        bad = obstacle_clearance(points, layout, ground=ground) <= gap
        if not bad.any() or isinstance(spawn, FixedSpawn):
            break
        rows = None if parameters is None else {k: v[bad] for k, v in parameters.items()}
        redraw = sample_spawn(spawn, world, int(bad.sum()), rng, rows)
        points = points.copy()
        points[bad] = redraw
    return points


__all__ = [
    "OBSTACLE_FIELDS",
    "SPAWN_RETRIES",
    "clear_of_obstacles",
    "fixed_sizes",
    "padded_obstacles",
    "size_fixed_obstacles",
]
