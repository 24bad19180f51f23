"""Another body relative to the aircraft: an agent of the same game, or the target."""

from __future__ import annotations

from functools import cached_property
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sensors._frames import to_frame
from uavspec.sensors._world_kernel import relative_world_reading
from uavspec.sensors.base import PHYSICAL_LIMIT, Sensor, SensorConfig
from uavspec.sensors.registry import SENSORS
from uavspec.sim import _jit
from uavspec.sim.types import BodyState, Frame
from uavspec.spec.base import PositiveFloat

TARGET = "target"
"""The body name of the scenario's target (a static point) in relative sensors and outcomes."""


Quantity = Literal["position", "velocity", "acceleration"]


class RelativeConfig(SensorConfig):
    kind: Literal["relative"] = "relative"
    other: str = Field(
        description="The body observed: another agent's `name`, or `target` (the scenario's "
        "target, at rest)."
    )
    quantities: list[Quantity] = Field(
        default_factory=lambda: list[Quantity](["position"]),
        min_length=1,
        description="What is read, in this order: `position` (offset and distance), "
        "`velocity` (the other's velocity minus the aircraft's), `acceleration` (the other's "
        "mean acceleration over the last decision minus the aircraft's).",
    )
    frame: Literal["world", "heading", "body"] = Field(
        "heading",
        description="Frame of the offset and the relative velocity: world, heading (yaw "
        "only) or body.",
    )
    position_scale: PositiveFloat | None = Field(
        None, description="Length that maps to 1 [m]; default: the world's horizontal extent."
    )
    velocity_scale: PositiveFloat = Field(10.0, description="Speed that maps to 1 [m/s].")
    acceleration_scale: PositiveFloat = Field(
        10.0, description="Acceleration that maps to 1 [m/s^2]."
    )


@SENSORS.register("relative")
class Relative(Sensor):
    """With ``d = p_other - p`` and ``u = v_other - v`` (world frame) and ``R`` the world,
    heading (yaw) or body rotation::

        position.offset   = clip(R^T d / position_scale, -1, 1)            (3)
        position.distance = min(|d| / position_scale, 1)                   (1)
        velocity          = clip(R^T u / velocity_scale, -L, L)            (3)
        acceleration      = clip(R^T w / acceleration_scale, -L, L)        (3)

    with ``w = a_other - a`` the difference of the mean accelerations over the last decision
    (:attr:`~uavspec.sim.types.BodyState.acceleration`, 0 after a reset) and ``L`` =
    :data:`~uavspec.sensors.base.PHYSICAL_LIMIT`. The relative velocity is the
    world-frame difference turned into the frame (no ``omega x d`` term). The target is at rest.
    Another agent's body comes from ``frame.others`` (the multi-agent world fills it).
    """

    Config = RelativeConfig
    config: RelativeConfig

    @property
    def position_scale(self) -> float:
        return self.config.position_scale or self.scene.horizontal_extent

    @property
    def reads_acceleration(self) -> bool:
        return "acceleration" in self.config.quantities

    def components(self) -> list[tuple[str, int]]:
        widths = {
            "position": [("offset", 3), ("distance", 1)],
            "velocity": [("velocity", 3)],
            "acceleration": [("acceleration", 3)],
        }
        return [c for q in self.config.quantities for c in widths[q]]

    @cached_property
    def _quantity_codes(self) -> np.ndarray:
        """The quantities as the kernel takes them: 0 position, 1 velocity."""
        return np.array([0 if q == "position" else 1 for q in self.config.quantities], np.int64)

    def _body(self, frame: Frame) -> BodyState | None:
        """The other agent's body (None for the target)."""
        if self.config.other == TARGET:
            return None
        if frame.others is None or self.config.other not in frame.others:
            known = sorted(frame.others or {})
            raise ValueError(
                f"relative sensor {self.name!r} reads agent {self.config.other!r}, but the "
                f"frame has {known or 'no other agents'} (several agents need the game env)"
            )
        return frame.others[self.config.other]

    def _other(self, frame: Frame) -> tuple[np.ndarray, np.ndarray]:
        body = self._body(frame)
        if body is None:
            return frame.target, np.zeros_like(frame.body.velocity)
        return body.position, body.velocity

    def _relative_acceleration(self, frame: Frame) -> np.ndarray:
        own, other = frame.body.acceleration, self._body(frame)
        if own is None or (other is not None and other.acceleration is None):
            raise ValueError(
                f"relative sensor {self.name!r} reads accelerations, which the frames of the "
                "world carry (uavspec.sim.world); this frame has none"
            )
        return (np.zeros_like(own) if other is None else other.acceleration) - own

    def read(self, frame: Frame) -> np.ndarray:
        position, velocity = self._other(frame)
        kernel = "acceleration" not in self.config.quantities
        if kernel and self.config.frame == "world" and _jit.backend() == "numba":
            return relative_world_reading(
                _f64(frame.body.position), _f64(frame.body.velocity), _f64(position),
                _f64(velocity), self._quantity_codes, float(self.position_scale),
                float(self.config.velocity_scale), PHYSICAL_LIMIT,
            )  # fmt: skip
        attitude, which = frame.body.attitude, self.config.frame
        parts = []
        for quantity in self.config.quantities:
            if quantity == "position":
                d = position - frame.body.position
                d = d if which == "world" else to_frame(d, attitude, which)
                d = d / self.position_scale
                distance = np.minimum(np.linalg.norm(d, axis=1, keepdims=True), 1.0)
                parts += [np.clip(d, -1.0, 1.0), distance]
            else:
                if quantity == "velocity":
                    u, scale = velocity - frame.body.velocity, self.config.velocity_scale
                else:
                    u, scale = self._relative_acceleration(frame), self.config.acceleration_scale
                u = u if which == "world" else to_frame(u, attitude, which)
                parts.append(np.clip(u / scale, -PHYSICAL_LIMIT, PHYSICAL_LIMIT))
        return np.concatenate(parts, axis=1).astype(np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        low: list[float] = []
        high: list[float] = []
        for quantity in self.config.quantities:
            if quantity == "position":
                low += [-1.0, -1.0, -1.0, 0.0]
                high += [1.0, 1.0, 1.0, 1.0]
            else:
                low += [-PHYSICAL_LIMIT] * 3
                high += [PHYSICAL_LIMIT] * 3
        return np.array(low, np.float32), np.array(high, np.float32)


def _f64(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float64)
