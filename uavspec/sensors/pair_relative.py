"""The offset and relative velocity between two named bodies, neither needing to be the
observing aircraft (e.g. the defender relative to the attacker, the attacker relative to the
flag)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import body_at
from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig, constant_bounds
from uavspec.sensors.registry import SENSORS
from uavspec.sim.types import Frame
from uavspec.spec.base import PositiveFloat

PairQuantity = Literal["position", "velocity"]


class PairRelativeConfig(SensorConfig):
    kind: Literal["pair_relative"] = "pair_relative"
    between: tuple[str, str] = Field(
        description="The two bodies [a, b], b read relative to a: `self` (this aircraft), "
        "`target` (the scenario's target, at rest), or another agent's `name`."
    )
    quantities: list[PairQuantity] = Field(
        default_factory=lambda: list[PairQuantity](["position", "velocity"]),
        min_length=1,
        description="What is read, in this order: `position` (the offset p_b - p_a), "
        "`velocity` (v_b - v_a); world frame.",
    )
    position_scale: PositiveFloat | None = Field(
        None, description="Length that maps to 1 [m]; default: the world's horizontal extent."
    )
    velocity_scale: PositiveFloat = Field(10.0, description="Speed that maps to 1 [m/s].")


@SENSORS.register("pair_relative")
class PairRelative(Sensor):
    """With ``between = [a, b]`` and positions ``p``, velocities ``v`` (world frame)::

        position = clip((p_b - p_a) / position_scale, -L, L)       (3)
        velocity = clip((v_b - v_a) / velocity_scale, -L, L)       (3)

    ``L`` = :data:`~uavspec.sensors.base.PHYSICAL_LIMIT`. A body is ``self`` (the observing
    aircraft), ``target`` (at rest) or another agent of the game (``frame.others``, which the
    multi-agent world fills). Chen et al. 2024 (Drones 8(8):365) observe the defender relative
    to the attacker and the attacker relative to the target: two of these sensors.
    """

    Config = PairRelativeConfig
    config: PairRelativeConfig

    @property
    def position_scale(self) -> float:
        return self.config.position_scale or self.scene.horizontal_extent

    def components(self) -> list[tuple[str, int]]:
        return [(q, 3) for q in self.config.quantities]

    def read(self, frame: Frame) -> np.ndarray:
        term = f"pair_relative sensor {self.name!r}"
        p_a, v_a = body_at(frame, self.config.between[0], term)
        p_b, v_b = body_at(frame, self.config.between[1], term)
        parts = [
            (p_b - p_a) / self.position_scale
            if quantity == "position"
            else (v_b - v_a) / self.config.velocity_scale
            for quantity in self.config.quantities
        ]
        reading = np.clip(np.concatenate(parts, axis=1), -PHYSICAL_LIMIT, PHYSICAL_LIMIT)
        return reading.astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return constant_bounds(self.width, -PHYSICAL_LIMIT, PHYSICAL_LIMIT)
