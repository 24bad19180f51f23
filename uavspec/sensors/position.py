"""Absolute world position. Privileged: a GNSS fix the studies may not allow; it is part of an
observation only when a spec lists it."""

from __future__ import annotations

from functools import cached_property
from typing import Literal

import numpy as np

from uavspec.sensors._world_kernel import position_reading
from uavspec.sensors.base import Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim import _jit
from uavspec.sim.types import Frame

LIMIT = 2.0
"""The reading's bound on each axis (the world is [-1, 1])."""


class PositionConfig(SensorConfig):
    kind: Literal["position"] = "position"


@SENSORS.register("position")
class Position(Sensor):
    """Position mapped to [-1, 1] over the world: box ``2 (x - x0) / (x1 - x0) - 1`` (and y),
    cylinder ``(x - cx) / radius`` (and y); height ``2 (z - ground) / ceiling - 1``. Clipped to
    [-2, 2]: outside the world (where the episode ends unless ``out_of_bounds`` is off) the
    reading follows the aircraft for half a world's width, then stays."""

    Config = PositionConfig

    def components(self) -> list[tuple[str, int]]:
        return [("x", 1), ("y", 1), ("z", 1)]

    @cached_property
    def _box(self) -> tuple[np.ndarray, np.ndarray]:
        """A box world's lower x/y corner and x/y extent (2,) [m]."""
        s = self.scene
        lo = np.array([s.world_x[0], s.world_y[0]])
        span = np.array([s.world_x[1] - s.world_x[0], s.world_y[1] - s.world_y[0]])
        return lo, span

    def read(self, frame: Frame) -> np.ndarray:
        p, s = frame.body.position, self.scene
        if s.world_shape == "box" and _jit.backend() == "numba":
            lo, span = self._box
            p = np.ascontiguousarray(p, dtype=np.float64)
            return position_reading(p, lo, span, float(s.ground), float(s.ceiling), LIMIT)
        if s.world_shape == "box":
            lo, span = self._box
            xy = 2.0 * (p[:, :2] - lo) / span - 1.0
        else:
            xy = (p[:, :2] - np.asarray(s.world_center)) / s.world_radius
        z = 2.0 * (p[:, 2:3] - s.ground) / s.ceiling - 1.0
        return np.clip(np.concatenate([xy, z], axis=1), -LIMIT, LIMIT).astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, -LIMIT, LIMIT)
