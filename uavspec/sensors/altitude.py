"""Height above the ground, as a rangefinder or barometer reads it."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame


class AltitudeConfig(SensorConfig):
    kind: Literal["altitude"] = "altitude"


@SENSORS.register("altitude")
class Altitude(Sensor):
    """``(z - ground) / ceiling``: 0 on the ground, 1 at the ceiling."""

    Config = AltitudeConfig

    def components(self) -> list[tuple[str, int]]:
        return [("height", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        z = frame.body.position[:, 2:3]
        return ((z - self.scene.ground) / self.scene.ceiling).astype(np.float32)
