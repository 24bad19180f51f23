"""World-frame velocity (x east, y north, z up)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat


class VelocityWorldConfig(SensorConfig):
    kind: Literal["velocity_world"] = "velocity_world"
    velocity_scale: PositiveFloat = Field(10.0, description="Speed that maps to 1 [m/s].")


@SENSORS.register("velocity_world")
class VelocityWorld(Sensor):
    """``v / velocity_scale`` in the world frame (not clipped)."""

    Config = VelocityWorldConfig
    config: VelocityWorldConfig

    def components(self) -> list[tuple[str, int]]:
        return [("x", 1), ("y", 1), ("z", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        return (frame.body.velocity / self.config.velocity_scale).astype(np.float32)
