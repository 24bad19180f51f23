"""Building blocks shared by every spec model: strict, frozen, self-documenting."""

from __future__ import annotations

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field


class StrictModel(BaseModel):
    """Unknown keys are errors, values are validated (defaults too) and never mutated."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


def _ordered(bounds: tuple[float, float]) -> tuple[float, float]:
    lo, hi = bounds
    if lo > hi:
        raise ValueError(f"range must be [low, high] with low <= high, but got [{lo}, {hi}]")
    return bounds


Vec3 = tuple[float, float, float]
"""A 3-vector in metres (or m/s), world frame: x east, y north, z up."""

Range = Annotated[tuple[float, float], AfterValidator(_ordered)]
"""A closed interval ``[low, high]``; a value is sampled uniformly from it where it is random."""

PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]
Probability = Annotated[float, Field(ge=0, le=1)]


def as_range(value: float | tuple[float, float]) -> tuple[float, float]:
    """A scalar ``v`` means the degenerate range ``[v, v]``."""
    if isinstance(value, tuple):
        return value
    return (float(value), float(value))
