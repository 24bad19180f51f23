"""The last action applied (after axis locks), one element per action channel."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.sensors.base import Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame


class PreviousActionConfig(SensorConfig):
    kind: Literal["previous_action"] = "previous_action"


@SENSORS.register("previous_action")
class PreviousAction(Sensor):
    """``frame.action`` as it is, already in [-1, 1]; zeros after reset."""

    Config = PreviousActionConfig

    @property
    def width(self) -> int:
        return len(self.scene.action_names)

    def components(self) -> list[tuple[str, int]]:
        return [(name, 1) for name in self.scene.action_names]

    def read(self, frame: Frame) -> np.ndarray:
        return np.asarray(frame.action, dtype=np.float32).reshape(len(frame.step), self.width)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, -1.0, 1.0)
