"""Inertial and attitude readings: body velocity, roll and pitch, heading, body rates."""

from __future__ import annotations

import math
from functools import cached_property
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors._body_kernel import imu_reading
from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim import _jit
from uavspec.sim._ufunc import clip
from uavspec.sim.rotation import quat_to_euler, world_to_body
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat


class ImuConfig(SensorConfig):
    kind: Literal["imu"] = "imu"
    velocity_scale: PositiveFloat = Field(10.0, description="Speed that maps to 1 [m/s].")
    rate_scale: PositiveFloat = Field(math.pi, description="Body rate that maps to 1 [rad/s].")
    include_yaw: bool = Field(True, description="Add sin and cos of the heading.")


@SENSORS.register("imu")
class Imu(Sensor):
    """``[R^T v / velocity_scale, roll / pi, pitch / pi, sin yaw, cos yaw, omega / rate_scale]``
    (``R`` body -> world, ``omega`` body rates); the yaw pair is left out with
    ``include_yaw: false``. Fast flight reads beyond 1: velocity and rates are clipped to
    ±:data:`~uavspec.sensors.base.PHYSICAL_LIMIT` (50 m/s and 900 deg/s at the default
    scales); roll and pitch are in [-1, 1], the yaw pair on the unit circle."""

    Config = ImuConfig
    config: ImuConfig

    def components(self) -> list[tuple[str, int]]:
        yaw = [("yaw_sin_cos", 2)] if self.config.include_yaw else []
        return [("velocity", 3), ("roll_pitch", 2), *yaw, ("angular_velocity", 3)]

    def read(self, frame: Frame) -> np.ndarray:
        body, cfg = frame.body, self.config
        if _jit.backend() == "numba":
            reading = imu_reading(
                body.velocity, body.attitude, body.angular_velocity, cfg.velocity_scale,
                cfg.rate_scale, cfg.include_yaw,
            )  # fmt: skip
            return clip(reading, *self._bounds)  # np.clip's numbers
        euler = quat_to_euler(body.attitude)
        parts = [
            world_to_body(body.velocity, body.attitude) / cfg.velocity_scale,
            euler[:, :2] / np.pi,
        ]
        if cfg.include_yaw:
            parts.append(np.stack([np.sin(euler[:, 2]), np.cos(euler[:, 2])], axis=1))
        parts.append(body.angular_velocity / cfg.rate_scale)
        return np.clip(np.concatenate(parts, axis=1).astype(np.float32), *self.bounds())

    @cached_property
    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`bounds`, derived once (what every reading is clipped to)."""
        return self.bounds()

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        yaw = [1.0, 1.0] if self.config.include_yaw else []
        high = np.array([*[PHYSICAL_LIMIT] * 3, 1.0, 1.0, *yaw, *[PHYSICAL_LIMIT] * 3])
        return -high.astype(np.float32), high.astype(np.float32)
