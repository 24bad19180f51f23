"""What happened on a decision step: success, crashes, leaving the world, the time limit."""

from __future__ import annotations

import numpy as np

from uavspec.sim.geometry import obstacle_clearance
from uavspec.sim.types import Events, Frame, SceneInfo
from uavspec.spec.task import Termination


def outside_world(position: np.ndarray, scene: SceneInfo) -> np.ndarray:
    """(N,) whether positions (N, 3) [m] left the world: outside the box's x/y extent (or the
    cylinder's radius around its centre) or above ``ground + ceiling``. Below the ground is a
    ground crash, not out of bounds."""
    x, y, z = position[:, 0], position[:, 1], position[:, 2]
    if scene.world_shape == "box":
        (x0, x1), (y0, y1) = scene.world_x, scene.world_y
        out = (x < x0) | (x > x1) | (y < y0) | (y > y1)
    else:
        cx, cy = scene.world_center
        out = np.hypot(x - cx, y - cy) > scene.world_radius
    return out | (z > scene.ground + scene.ceiling)


def detect_events(frame: Frame, scene: SceneInfo, termination: Termination) -> Events:
    """The events of ``frame`` (N envs), each (N,) bool.

    - success: ``|p - target| <= target_radius``
    - crash_ground: ``z - collision_radius <= ground``
    - crash_obstacle: ``clearance <= collision_radius`` (signed distance to the nearest obstacle)
    - out_of_bounds: :func:`outside_world`
    - timeout: ``step >= termination.max_steps``
    - obstacle_trigger: ``collision_radius < clearance <= collision_radius + trigger_margin``

    A termination flag set to false (``crash_ground``, ``crash_obstacle``, ``out_of_bounds``)
    suppresses that event: it is reported false and the episode goes on. ``obstacle_trigger``
    is about contact, not the event, so touching an obstacle never triggers it even when
    ``crash_obstacle`` is off.
    """
    p = frame.body.position
    success = np.linalg.norm(p - frame.target, axis=1) <= scene.target_radius
    ground = (p[:, 2] - scene.collision_radius <= scene.ground) & termination.crash_ground
    clearance = obstacle_clearance(p, frame.obstacles, ground=scene.ground)
    contact = clearance <= scene.collision_radius
    trigger = ~contact & (clearance <= scene.collision_radius + scene.trigger_margin)
    return Events(
        success=success,
        crash_ground=ground,
        crash_obstacle=contact & termination.crash_obstacle,
        out_of_bounds=outside_world(p, scene) & termination.out_of_bounds,
        timeout=np.asarray(frame.step) >= termination.max_steps,
        obstacle_trigger=trigger,
    )


__all__ = ["detect_events", "outside_world"]
