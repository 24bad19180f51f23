"""Scenes and frames for the sensor tests."""

from __future__ import annotations

import numpy as np

from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, Frame, ObstacleArrays, SceneInfo


def make_scene(shape: str = "box", **over) -> SceneInfo:
    fields = dict(
        world_shape=shape, world_x=(-20.0, 20.0), world_y=(-10.0, 20.0), world_center=(2.0, 3.0),
        world_radius=25.0, ground=1.0, ceiling=30.0, target_radius=1.5, trigger_margin=1.0,
        collision_radius=0.25, action_names=("vx", "vy", "vz", "yaw_rate"), control_period=0.1,
        max_steps=100,
    )  # fmt: skip
    fields.update(over)
    return SceneInfo(**fields)


def make_frame(
    position, *, yaw=None, attitude=None, velocity=None, rates=None, target=None,
    obstacles: ObstacleArrays | None = None, action=None, step=None, acceleration=None,
) -> Frame:  # fmt: skip
    p = np.asarray(position, dtype=np.float64).reshape(-1, 3)
    n = len(p)
    if attitude is None:
        attitude = quat_from_yaw(np.zeros(n) if yaw is None else np.asarray(yaw, dtype=float))
    body = BodyState(
        p,
        np.zeros((n, 3)) if velocity is None else np.asarray(velocity, dtype=float).reshape(n, 3),
        np.asarray(attitude, dtype=float).reshape(n, 4),
        np.zeros((n, 3)) if rates is None else np.asarray(rates, dtype=float).reshape(n, 3),
        np.zeros((n, 3)) if acceleration is None else np.asarray(acceleration, float).reshape(n, 3),
    )
    tgt = np.full((n, 3), 1e6) if target is None else np.asarray(target, float).reshape(n, 3)
    return Frame(
        body,
        tgt,
        ObstacleArrays.empty(n) if obstacles is None else obstacles,
        np.zeros((n, 4)) if action is None else np.asarray(action, dtype=float).reshape(n, 4),
        np.zeros(n, dtype=np.int64) if step is None else np.asarray(step, dtype=np.int64),
    )


def cylinders(rows, n: int = 1) -> ObstacleArrays:
    c = np.repeat(np.asarray(rows, dtype=float).reshape(1, -1, 4), n, axis=0)
    empty = ObstacleArrays.empty(n)
    return ObstacleArrays(c, np.ones(c.shape[:2], bool), empty.boxes, empty.box_mask,
                          empty.spheres, empty.sphere_mask)  # fmt: skip
