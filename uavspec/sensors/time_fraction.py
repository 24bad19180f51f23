"""Elapsed fraction of the episode's step budget."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.sensors.base import Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame


class TimeFractionConfig(SensorConfig):
    kind: Literal["time_fraction"] = "time_fraction"


@SENSORS.register("time_fraction")
class TimeFraction(Sensor):
    """``step / max_steps`` in [0, 1]: lets a policy under a time limit know how late it is."""

    Config = TimeFractionConfig

    def components(self) -> list[tuple[str, int]]:
        return [("fraction", 1)]

    def read(self, frame: Frame) -> np.ndarray:
        return (frame.step / self.scene.max_steps).astype(np.float32)[:, None]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, 0.0, 1.0)
