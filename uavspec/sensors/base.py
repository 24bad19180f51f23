"""The contract of a sensor: a named, fixed-width reading of a :class:`~uavspec.sim.types.Frame`."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from pydantic import Field

from uavspec.sim.types import Frame, SceneInfo
from uavspec.spec.base import StrictModel
from uavspec.spec.distributions import NonNegativeOrDist, ProbabilityOrDist


class SensorConfig(StrictModel):
    """Fields every sensor has. Subclasses add ``kind: Literal[...]`` and their own fields."""

    name: str | None = Field(None, description="Unique name in the observation; default: kind.")
    noise_std: NonNegativeOrDist = Field(
        0.0,
        description="Std of additive Gaussian noise, in the reading's normalised units; a "
        "distribution is drawn per env at each reset.",
    )
    dropout: ProbabilityOrDist = Field(
        0.0,
        description="Probability that a reading element is lost (replaced by its null value); "
        "a distribution is drawn per env at each reset.",
    )
    stack: int = Field(
        1, ge=1, le=16, description="Frame stack: the last k readings, newest first."
    )


PHYSICAL_LIMIT = 5.0
"""Readings of unbounded physical quantities (velocities, rates, positions beyond the world)
are clipped to this many scale units, far beyond what the dynamics reach in flight."""


def constant_bounds(width: int, low: float, high: float) -> tuple[np.ndarray, np.ndarray]:
    """(width,) float32 arrays of ``low`` and of ``high``."""
    return np.full(width, low, dtype=np.float32), np.full(width, high, dtype=np.float32)


class Sensor(ABC):
    """Reads N envs at once. ``read`` is pure; noise, dropout and stacking are applied outside."""

    Config: ClassVar[type[SensorConfig]]

    def __init__(self, config: SensorConfig, scene: SceneInfo) -> None:
        self.config = config
        self.scene = scene

    @property
    def name(self) -> str:
        return self.config.name or str(getattr(self.config, "kind"))  # noqa: B009

    @property
    def reads_acceleration(self) -> bool:
        """Whether ``read`` needs the bodies' :attr:`~uavspec.sim.types.BodyState.acceleration`
        (the one-agent simulator computes it only then)."""
        return False

    @property
    def reads_end_code(self) -> bool:
        """Whether ``read`` needs :attr:`~uavspec.sim.types.Frame.end_code` (the game fills it
        only then)."""
        return False

    @abstractmethod
    def components(self) -> list[tuple[str, int]]:
        """The reading's layout: ``(component name, width)`` pairs, in order."""

    @property
    def width(self) -> int:
        return sum(w for _, w in self.components())

    @abstractmethod
    def read(self, frame: Frame) -> np.ndarray:
        """Clean reading, (N, width) float32, each element within :meth:`bounds`."""

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(width,) float32 lowest and highest values ``read`` returns, element by element.

        ``-inf`` / ``inf`` (the default) declare an unbounded element; every built-in sensor
        bounds all of its elements (see each sensor's docstring).
        """
        return constant_bounds(self.width, -np.inf, np.inf)

    def null_value(self) -> np.ndarray:
        """(width,) value a dropped-out element takes; zeros unless the sensor says otherwise."""
        return np.zeros(self.width, dtype=np.float32)
