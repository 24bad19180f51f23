"""The target relative to the aircraft (detection of the target, never its absolute position)."""

from __future__ import annotations

from functools import cached_property
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors._body_kernel import target_relative_reading
from uavspec.sensors._frames import to_frame
from uavspec.sensors.base import Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim import _jit
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat


class TargetRelativeConfig(SensorConfig):
    kind: Literal["target_relative"] = "target_relative"
    frame: Literal["heading", "body"] = Field(
        "heading", description="Express the offset in the heading (yaw-only) or body frame."
    )
    scale: PositiveFloat | None = Field(
        None, description="Length that maps to 1 [m]; default: the world's horizontal extent."
    )


@SENSORS.register("target_relative")
class TargetRelative(Sensor):
    """``offset = clip(R^T (target - p) / scale, -1, 1)`` and ``distance = min(|target - p| /
    scale, 1)``, with ``R`` the heading (yaw) or body rotation."""

    Config = TargetRelativeConfig
    config: TargetRelativeConfig

    @cached_property
    def scale(self) -> float:
        return self.config.scale or self.scene.horizontal_extent

    def components(self) -> list[tuple[str, int]]:
        return [("offset", 3), ("distance", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        if _jit.backend() == "numba":
            return target_relative_reading(
                frame.body.position, frame.body.attitude, frame.target, self.scale,
                self.config.frame,
            )  # fmt: skip
        rel = to_frame(frame.target - frame.body.position, frame.body.attitude, self.config.frame)
        rel = rel / self.scale
        dist = np.minimum(np.linalg.norm(rel, axis=1, keepdims=True), 1.0)
        return np.concatenate([np.clip(rel, -1.0, 1.0), dist], axis=1).astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([-1, -1, -1, 0], np.float32), np.ones(4, np.float32)
