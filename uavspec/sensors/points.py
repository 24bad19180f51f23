"""The points of interest of a search task, relative to the aircraft, with visited flags."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors._frames import to_frame
from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat


class PointsConfig(SensorConfig):
    kind: Literal["points"] = "points"
    frame: Literal["world", "heading", "body"] = Field(
        "heading", description="Frame of the offsets: world, heading (yaw only) or body."
    )
    horizontal: bool = Field(True, description="Read x and y only (planar worlds).")
    position_scale: PositiveFloat | None = Field(
        None, description="Length that maps to 1 [m]; default: the world's horizontal extent."
    )
    visited_flag: Literal["zero_when_visited", "one_when_visited"] = Field(
        "zero_when_visited",
        description="The flag's value: 1 for a point still to visit and 0 once visited (the "
        "paper's), or the reverse.",
    )


@SENSORS.register("points")
class Points(Sensor):
    """Per point ``k`` of the scenario's ``points.count``: ``clip(R^T (q_k - p) / position_scale, -L, L)`` (x, y, and
    z unless ``horizontal``) and its flag, with ``q_k`` the point, ``p`` the aircraft, ``R``
    the world, heading or body rotation of ``frame`` and ``L`` =
    :data:`~uavspec.sensors.base.PHYSICAL_LIMIT`; the flag is 1 until the point is visited
    and 0 after (``visited_flag: zero_when_visited``, Källström & Heintz 2020) or the reverse.
    Games with ``scenario.points`` only."""

    Config = PointsConfig
    config: PointsConfig

    @property
    def position_scale(self) -> float:
        return self.config.position_scale or self.scene.horizontal_extent

    @property
    def _axes(self) -> int:
        return 2 if self.config.horizontal else 3

    @property
    def count(self) -> int:
        return self.scene.points

    def components(self) -> list[tuple[str, int]]:
        if self.count == 0:
            raise ValueError(f"sensor {self.name!r} reads scenario.points, which this spec lacks")
        return [
            part
            for k in range(self.count)
            for part in ((f"point{k}.offset", self._axes), (f"point{k}.flag", 1))
        ]

    def read(self, frame: Frame) -> np.ndarray:
        n, count = frame.step.shape[0], self.count
        if frame.points is None or frame.visited is None:
            return np.tile(self.null_value(), (n, 1)).astype(np.float32)
        offsets = frame.points - frame.body.position[:, None, :]  # (N, K, 3)
        if self.config.frame != "world":
            flat = offsets.reshape(n * count, 3)
            attitude = np.repeat(frame.body.attitude, count, axis=0)
            offsets = to_frame(flat, attitude, self.config.frame).reshape(n, count, 3)
        scaled = np.clip(offsets[..., : self._axes] / self.position_scale, -PHYSICAL_LIMIT,
                         PHYSICAL_LIMIT)  # fmt: skip
        visited = frame.visited.astype(np.float64)
        flag = 1.0 - visited if self.config.visited_flag == "zero_when_visited" else visited
        return np.concatenate([scaled, flag[..., None]], axis=2).reshape(n, -1).astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        per = [-PHYSICAL_LIMIT] * self._axes + [0.0]
        high = [PHYSICAL_LIMIT] * self._axes + [1.0]
        return (np.array(per * self.count, np.float32),
                np.array(high * self.count, np.float32))  # fmt: skip
