"""What happened on a decision step: success, crashes, leaving the world, the time limit."""

from __future__ import annotations

import functools
import math

import numpy as np

from uavspec.sim import _events_kernel, _jit
from uavspec.sim.geometry import obstacle_clearance
from uavspec.sim.sweep import GOLDEN_ITERATIONS, segment_point_distance, swept_obstacle_contact
from uavspec.sim.types import Events, Frame, SceneInfo, oriented_boxes
from uavspec.spec.task import Termination


def outside_world(position: np.ndarray, scene: SceneInfo) -> np.ndarray:
    """(...) whether positions (..., 3) [m] left the world: outside the box's x/y extent (or the
    cylinder's radius around its centre) or above ``ground + ceiling``. Below the ground is a
    ground crash, not out of bounds. A planar world has its x/y extent only."""
    x, y, z = position[..., 0], position[..., 1], position[..., 2]
    if scene.world_shape != "cylinder":
        (x0, x1), (y0, y1) = scene.world_x, scene.world_y
        out = (x < x0) | (x > x1) | (y < y0) | (y > y1)
    else:
        cx, cy = scene.world_center
        out = np.hypot(x - cx, y - cy) > scene.world_radius
    return out if scene.planar else out | (z > scene.ground + scene.ceiling)


def detect_events(
    frame: Frame, scene: SceneInfo, termination: Termination, path: np.ndarray | None = None
) -> Events:
    """The events of ``frame`` (N envs), each (N,) bool, decided along the ``path`` flown.

    ``path`` (R + 1, N, 3) holds the positions at the decision's start and after each of its
    ``R`` physics steps (:meth:`Dynamics.step_path`); each physics step is a straight segment
    and the events are those of the first segment on which any holds (swept tests, so that no
    trunk or target is tunnelled through between two decisions). Without a path the frame's
    position alone is tested (a path of one point).

    - success: the segment passes within ``target_radius`` of the target
    - crash_ground: ``z - collision_radius <= ground`` at a segment's end (never in a planar
      world, which has no ground)
    - crash_obstacle: the segment passes within ``collision_radius`` of an obstacle's surface
      (signed distance, :mod:`uavspec.sim.sweep`)
    - out_of_bounds: :func:`outside_world` at a segment's end (the world is convex)
    - timeout: ``step >= termination.max_steps``
    - obstacle_trigger: at the decision's end, ``collision_radius < clearance <=
      collision_radius + trigger_margin``

    A termination flag set to false (``target_success``, ``crash_ground``, ``crash_obstacle``,
    ``out_of_bounds``) suppresses that event: it is reported false and the episode goes on. ``obstacle_trigger``
    is about contact, not the event, so touching an obstacle never triggers it even when
    ``crash_obstacle`` is off.
    """
    p = frame.body.position
    if path is None:
        path = p[None]
    if path.shape[0] == 1:
        path = np.concatenate([path, path])
    cr = scene.collision_radius
    target_radius = scene.target_radius if termination.target_success else -1.0  # never within
    obstacles = frame.obstacles
    open_field = not (
        obstacles.cylinders.shape[1] or obstacles.boxes.shape[1] or obstacles.spheres.shape[1]
    )
    no_zone = open_field and math.isfinite(cr + scene.trigger_margin)  # clearance +inf
    if _jit.backend() == "numba":  # one pass per env: contact, first events, trigger zone
        first = _events_kernel.detect(
            path, p,
            (obstacles.cylinders, obstacles.cylinder_mask, oriented_boxes(obstacles.boxes),
             obstacles.box_mask, obstacles.spheres, obstacles.sphere_mask),
            cr, scene.ground, GOLDEN_ITERATIONS, termination.crash_obstacle and not open_field,
            frame.target, target_radius, termination.crash_ground and not scene.planar,
            termination.out_of_bounds, scene.world_shape != "cylinder", _world_bounds(scene),
            None if no_zone else (cr, cr + scene.trigger_margin),
        )  # fmt: skip
        success, ground, obstacle_hit, out, trigger = first
    else:
        if termination.crash_obstacle and not open_field:
            obstacle = swept_obstacle_contact(path, obstacles, cr, scene.ground)
        else:
            obstacle = np.zeros((path.shape[0] - 1, path.shape[1]), dtype=bool)
        success, ground, obstacle_hit, out = _first_events(
            path, obstacle, frame, scene, termination, target_radius
        )
        if no_zone:
            trigger = np.zeros(path.shape[1], dtype=bool)  # never in the zone
        else:
            clearance = obstacle_clearance(p, obstacles, ground=scene.ground)
            trigger = (clearance > cr) & (clearance <= cr + scene.trigger_margin)
    return Events(
        success=success,
        crash_ground=ground,
        crash_obstacle=obstacle_hit,
        out_of_bounds=out,
        timeout=np.asarray(frame.step) >= termination.max_steps,
        obstacle_trigger=trigger,
    )


def _first_events(
    path: np.ndarray,
    obstacle: np.ndarray,
    frame: Frame,
    scene: SceneInfo,
    termination: Termination,
    target_radius: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The numpy reference of the first-event search: each (N,) bool."""
    a, b = path[:-1], path[1:]  # (R, N, 3): the segments
    success = segment_point_distance(a, b, frame.target[None]) <= target_radius
    # z is linear along a segment: its ends are its extremes (the start was the last end)
    crash_ground = termination.crash_ground and not scene.planar
    ground = (b[..., 2] - scene.collision_radius <= scene.ground) & crash_ground
    out = outside_world(b, scene) & termination.out_of_bounds
    happened = success | ground | obstacle | out
    first = np.argmax(happened, axis=0)  # the first segment with an event (0 if none)
    rows = np.arange(path.shape[1])
    return success[first, rows], ground[first, rows], obstacle[first, rows], out[first, rows]


@functools.lru_cache(maxsize=64)
def _world_bounds(scene: SceneInfo) -> np.ndarray:
    """The world's extent as the kernel takes it (see :func:`_events_kernel.first_events`)."""
    top = np.inf if scene.planar else scene.ground + scene.ceiling
    if scene.world_shape != "cylinder":
        return np.array([*scene.world_x, *scene.world_y, top], dtype=np.float64)
    return np.array([*scene.world_center, scene.world_radius, top], dtype=np.float64)


__all__ = ["detect_events", "outside_world"]
