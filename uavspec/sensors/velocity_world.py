"""World-frame velocity (x east, y north, z up)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors._world_kernel import scaled_reading
from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim import _jit
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat


class VelocityWorldConfig(SensorConfig):
    kind: Literal["velocity_world"] = "velocity_world"
    velocity_scale: PositiveFloat = Field(10.0, description="Speed that maps to 1 [m/s].")


@SENSORS.register("velocity_world")
class VelocityWorld(Sensor):
    """``v / velocity_scale`` in the world frame, clipped to
    ±:data:`~uavspec.sensors.base.PHYSICAL_LIMIT` (50 m/s at the default scale)."""

    Config = VelocityWorldConfig
    config: VelocityWorldConfig

    def components(self) -> list[tuple[str, int]]:
        return [("x", 1), ("y", 1), ("z", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        if _jit.backend() == "numba":
            v = np.ascontiguousarray(frame.body.velocity, dtype=np.float64)
            return scaled_reading(v, float(self.config.velocity_scale), PHYSICAL_LIMIT)
        v = frame.body.velocity / self.config.velocity_scale
        return np.clip(v, -PHYSICAL_LIMIT, PHYSICAL_LIMIT).astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, -PHYSICAL_LIMIT, PHYSICAL_LIMIT)
