"""The nearest zones of a planar world: the offset to each one's nearest boundary point, and
whether the aircraft is inside it."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame, SceneInfo
from uavspec.sim.zones import contains, nearest_boundary
from uavspec.spec.base import PositiveFloat


class ZonesConfig(SensorConfig):
    kind: Literal["zones"] = "zones"
    nearest: int = Field(
        1, ge=1, le=16, description="How many zones it reads, nearest (by signed distance) first."
    )
    zones: list[str] | None = Field(
        None, min_length=1, description="Names of `scenario.zones` it sees; default: every zone."
    )
    frame: Literal["world", "heading"] = Field(
        "heading", description="Frame of the offsets: world, or heading (yaw only)."
    )
    distance_scale: PositiveFloat = Field(1000.0, description="Length that maps to 1 [m].")


@SENSORS.register("zones")
class Zones(Sensor):
    """For the ``nearest`` zones ``k`` (of ``zones``), ordered by signed distance to their
    boundary (negative inside, :func:`uavspec.sim.zones.signed_distance`):
    ``clip(R^T (b_k - p_xy) / distance_scale, -L, L)`` (x, y) and ``inside_k`` (1 inside, else
    0), with ``b_k`` the nearest boundary point of zone ``k``, ``p_xy`` the aircraft, ``R`` the
    world or heading rotation of ``frame`` and ``L`` = :data:`~uavspec.sensors.base.
    PHYSICAL_LIMIT`. Inside a zone the offset points to the nearest way out. Planar worlds
    with ``scenario.zones`` only (a spec with fewer zones than ``nearest`` is refused at load
    time; built anyway, the missing ones read 0); every element is horizontal (the layout
    says ``xy``)."""

    Config = ZonesConfig
    config: ZonesConfig

    def __init__(self, config: ZonesConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.chosen = scene.zones.indices(config.zones)

    def components(self) -> list[tuple[str, int]]:
        return [
            part
            for k in range(self.config.nearest)
            for part in ((f"zone{k}.offset_xy", 2), (f"zone{k}.inside", 1))
        ]

    def read(self, frame: Frame) -> np.ndarray:
        p = frame.body.position[:, :2]
        seen = min(self.config.nearest, len(self.chosen))
        out = np.zeros((p.shape[0], self.config.nearest, 3), dtype=np.float32)
        if seen > 0:
            out[:, :seen] = self._nearest(frame, p, seen)
        return out.reshape(p.shape[0], -1)

    def _nearest(self, frame: Frame, p: np.ndarray, seen: int) -> np.ndarray:
        """(N, seen, 3) offset (x, y) and inside flag of the ``seen`` nearest zones."""
        distance, nearest = nearest_boundary(self.scene.zones, p)
        inside = contains(self.scene.zones, p)
        distance, nearest, inside = (x[:, self.chosen] for x in (distance, nearest, inside))
        signed = np.where(inside, -distance, distance)
        order = np.argsort(signed, axis=1, kind="stable")[:, :seen]  # (N, seen)
        offset = np.take_along_axis(nearest, order[..., None], axis=1) - p[:, None, :]
        if self.config.frame == "heading":
            c, s = np.cos(frame.yaw)[:, None], np.sin(frame.yaw)[:, None]
            x, y = offset[..., 0], offset[..., 1]
            offset = np.stack([c * x + s * y, c * y - s * x], axis=-1)  # R(-yaw) offset
        scaled = np.clip(offset / self.config.distance_scale, -PHYSICAL_LIMIT, PHYSICAL_LIMIT)
        flag = np.take_along_axis(inside, order, axis=1).astype(np.float64)[..., None]
        return np.concatenate([scaled, flag], axis=2)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        low = [-PHYSICAL_LIMIT, -PHYSICAL_LIMIT, 0.0] * self.config.nearest
        high = [PHYSICAL_LIMIT, PHYSICAL_LIMIT, 1.0] * self.config.nearest
        return np.array(low, np.float32), np.array(high, np.float32)
