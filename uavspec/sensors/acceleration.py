"""The aircraft's own acceleration over the last decision (an accelerometer without gravity)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors._frames import to_frame
from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat


class AccelerationConfig(SensorConfig):
    kind: Literal["acceleration"] = "acceleration"
    frame: Literal["world", "heading", "body"] = Field(
        "world", description="Frame of the reading: world, heading (yaw only) or body."
    )
    acceleration_scale: PositiveFloat = Field(
        10.0, description="Acceleration that maps to 1 [m/s^2]."
    )


@SENSORS.register("acceleration")
class Acceleration(Sensor):
    """``clip(R^T a / acceleration_scale, -L, L)`` with ``a = (v_t - v_{t-1}) / control
    period`` the mean world acceleration over the last decision (0 after a reset;
    :attr:`~uavspec.sim.types.BodyState.acceleration`), ``R`` the world, heading or body
    rotation and ``L`` = :data:`~uavspec.sensors.base.PHYSICAL_LIMIT`."""

    Config = AccelerationConfig
    config: AccelerationConfig

    @property
    def reads_acceleration(self) -> bool:
        return True

    def components(self) -> list[tuple[str, int]]:
        return [("x", 1), ("y", 1), ("z", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        a = frame.body.acceleration
        if a is None:
            raise ValueError(
                f"sensor {self.name!r} reads the acceleration, which the frames of the world "
                "carry (uavspec.sim.world); this frame has none"
            )
        if self.config.frame != "world":
            a = to_frame(a, frame.body.attitude, self.config.frame)
        scaled = a / self.config.acceleration_scale
        return np.clip(scaled, -PHYSICAL_LIMIT, PHYSICAL_LIMIT).astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, -PHYSICAL_LIMIT, PHYSICAL_LIMIT)
