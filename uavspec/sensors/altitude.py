"""Height above the ground, as a rangefinder or barometer reads it."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.sensors.base import Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim._ufunc import clip
from uavspec.sim.types import Frame

LOW, HIGH = -1.0, 2.0
"""Bounds of the reading (the world is [0, 1])."""


class AltitudeConfig(SensorConfig):
    kind: Literal["altitude"] = "altitude"


@SENSORS.register("altitude")
class Altitude(Sensor):
    """``(z - ground) / ceiling``: 0 on the ground, 1 at the ceiling; clipped to [-1, 2] (one
    ceiling height below the ground or above the ceiling, outside the world)."""

    Config = AltitudeConfig

    def components(self) -> list[tuple[str, int]]:
        return [("height", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        z = frame.body.position[:, 2:3]
        height = (z - self.scene.ground) / self.scene.ceiling
        return clip(height, LOW, HIGH).astype(np.float32)  # np.clip's numbers

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, LOW, HIGH)
