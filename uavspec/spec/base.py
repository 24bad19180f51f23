"""Building blocks shared by every spec model: strict, frozen, self-documenting.

Every number a spec holds is finite (``allow_inf_nan=False``): a ``.nan`` weight or an ``.inf``
radius is a validation error. Physical quantities (lengths, positions, speeds, masses, times)
are also bounded in magnitude by :data:`MAX_MAGNITUDE`, so that no value overflows the
simulator's arithmetic (a spawn range of ``1e308`` is refused at load time, not at reset).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

MAX_MAGNITUDE = 1e6
"""The largest magnitude of a physical quantity in a spec (1e6 m, m/s, kg, s, ...)."""

MAX_COUNT = 1_000_000
"""The largest count a spec may ask for (trees, rays, steps of a layout, stacked frames)."""


class StrictModel(BaseModel):
    """Unknown keys are errors, values are validated (defaults too) and never mutated.

    Numbers must be finite; a field that documents ``inf`` opts in with
    ``Field(allow_inf_nan=True)``.
    """

    model_config = ConfigDict(
        extra="forbid", frozen=True, validate_default=True, allow_inf_nan=False
    )


def _ordered(bounds: tuple[float, float]) -> tuple[float, float]:
    lo, hi = bounds
    if lo > hi:
        raise ValueError(f"range must be [low, high] with low <= high, but got [{lo}, {hi}]")
    return bounds


Scalar = Annotated[float, Field(ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE)]
"""A signed physical quantity (a coordinate [m], a velocity component [m/s], an angle)."""

Vec2 = tuple[Scalar, Scalar]
"""A horizontal point (x, y) in metres, world frame."""

Vec3 = tuple[Scalar, Scalar, Scalar]
"""A 3-vector in metres (or m/s), world frame: x east, y north, z up."""

Range = Annotated[tuple[Scalar, Scalar], AfterValidator(_ordered)]
"""A closed interval ``[low, high]``; a value is sampled uniformly from it where it is random."""

PositiveFloat = Annotated[float, Field(gt=0, le=MAX_MAGNITUDE)]
NonNegativeFloat = Annotated[float, Field(ge=0, le=MAX_MAGNITUDE)]
Probability = Annotated[float, Field(ge=0, le=1)]
Count = Annotated[int, Field(ge=0, le=MAX_COUNT)]
"""A non-negative number of things, at most :data:`MAX_COUNT`."""


def as_range(value: float | tuple[float, float]) -> tuple[float, float]:
    """A scalar ``v`` means the degenerate range ``[v, v]``."""
    if isinstance(value, tuple):
        return value
    return (float(value), float(value))
