"""Per-episode domain randomisation: a number in a spec may be a distribution instead.

Where a field's type is a ``*OrDist`` alias, a plain number stays that number in every env and
episode; a mapping discriminated by ``dist`` is drawn anew for each env at each reset::

    noise_std: 0.05                                    # fixed
    noise_std: {dist: uniform, low: 0.0, high: 0.08}   # U(low, high)
    noise_std: {dist: normal, mean: 0.04, std: 0.02, low: 0.0}   # N(mean, std^2), clipped
    noise_std: {dist: choice, values: [0.0, 0.05, 0.1]}          # one value, equally likely

The field's own bounds (``>= 0`` for a std, ``[0, 1]`` for a probability) apply to every value
a distribution can draw: a uniform's interval, a normal's clip range (which such a field then
requires) and each choice. :func:`draw` is the one sampler.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import AfterValidator, Field, model_validator

from uavspec.spec.base import StrictModel

Finite = Annotated[float, Field(allow_inf_nan=False)]


class UniformDist(StrictModel):
    """Uniform on ``[low, high]``."""

    dist: Literal["uniform"] = "uniform"
    low: Finite = Field(description="Lower end of the interval.")
    high: Finite = Field(description="Upper end of the interval.")

    @model_validator(mode="after")
    def _ordered(self) -> UniformDist:
        if self.low > self.high:
            raise ValueError(f"low must be <= high, but got low={self.low}, high={self.high}")
        return self

    @property
    def support(self) -> tuple[float, float]:
        return (self.low, self.high)

    def describe(self) -> str:
        return f"uniform[{self.low:g}, {self.high:g}]"


class NormalDist(StrictModel):
    """Gaussian ``N(mean, std^2)``, optionally clipped to ``[low, high]``."""

    dist: Literal["normal"] = "normal"
    mean: Finite = Field(description="Mean.")
    std: Annotated[Finite, Field(ge=0)] = Field(description="Standard deviation (>= 0).")
    low: Finite | None = Field(None, description="Clip draws below this value; none: no clip.")
    high: Finite | None = Field(None, description="Clip draws above this value; none: no clip.")

    @model_validator(mode="after")
    def _ordered(self) -> NormalDist:
        if self.low is not None and self.high is not None and self.low > self.high:
            raise ValueError(f"low must be <= high, but got low={self.low}, high={self.high}")
        return self

    @property
    def support(self) -> tuple[float, float]:
        low = -math.inf if self.low is None else self.low
        high = math.inf if self.high is None else self.high
        return (low, high)

    def describe(self) -> str:
        clip = ""
        if self.low is not None or self.high is not None:
            lo = "-inf" if self.low is None else f"{self.low:g}"
            hi = "inf" if self.high is None else f"{self.high:g}"
            clip = f" clipped to [{lo}, {hi}]"
        return f"normal(mean {self.mean:g}, std {self.std:g}){clip}"


class ChoiceDist(StrictModel):
    """One of ``values``, each equally likely."""

    dist: Literal["choice"] = "choice"
    values: list[Finite] = Field(min_length=1, description="The values to choose from.")

    @property
    def support(self) -> tuple[float, float]:
        return (min(self.values), max(self.values))

    def describe(self) -> str:
        return "choice[" + ", ".join(f"{v:g}" for v in self.values) + "]"


Distribution = Annotated[UniformDist | NormalDist | ChoiceDist, Field(discriminator="dist")]
"""A distribution of one number, by ``dist``: ``uniform``, ``normal`` or ``choice``."""

DISTRIBUTIONS = (UniformDist, NormalDist, ChoiceDist)


def is_random(value: object) -> bool:
    """Whether ``value`` is a distribution (rather than a plain number)."""
    return isinstance(value, DISTRIBUTIONS)


def _bounded(
    low: float | None, high: float | None, *, strict_low: bool = False, finite: bool = False
) -> Any:
    """A validator: every value a distribution can draw lies in the field's bounds (and, with
    ``finite``, below a finite largest value)."""
    rule = " and ".join(
        part
        for part in (
            None if low is None else f"{'>' if strict_low else '>='} {low:g}",
            None if high is None else f"<= {high:g}",
        )
        if part
    )

    def check(value: Any) -> Any:
        if not is_random(value):
            return value
        lo, hi = value.support
        bad_low = low is not None and (lo <= low if strict_low else lo < low)
        bad_high = high is not None and hi > high
        if finite and math.isinf(hi):
            raise ValueError(
                f"a distribution here needs a largest value, but {value.describe()} has none "
                "(give high)"
            )
        if bad_low or bad_high:
            hint = " (clip it with low and/or high)" if isinstance(value, NormalDist) else ""
            raise ValueError(
                f"every value drawn must be {rule}, but {value.describe()} can draw "
                f"values in [{lo:g}, {hi:g}]{hint}"
            )
        return value

    return AfterValidator(check)


FloatOrDist = Annotated[Finite | Distribution, Field(union_mode="left_to_right")]
"""A number, or a distribution drawn per env at each reset."""

NonNegativeOrDist = Annotated[
    Annotated[Finite, Field(ge=0)] | Distribution,
    Field(union_mode="left_to_right"),
    _bounded(0.0, None),
]
"""A number >= 0, or a distribution whose every draw is >= 0."""

PositiveOrDist = Annotated[
    Annotated[Finite, Field(gt=0)] | Distribution,
    Field(union_mode="left_to_right"),
    _bounded(0.0, None, strict_low=True),
]
"""A number > 0, or a distribution whose every draw is > 0."""

SizeOrDist = Annotated[
    Annotated[Finite, Field(gt=0)] | Distribution,
    Field(union_mode="left_to_right"),
    _bounded(0.0, None, strict_low=True, finite=True),
]
"""A size > 0, or a distribution whose every draw is > 0, with a finite largest value."""

ProbabilityOrDist = Annotated[
    Annotated[Finite, Field(ge=0, le=1)] | Distribution,
    Field(union_mode="left_to_right"),
    _bounded(0.0, 1.0),
]
"""A probability in [0, 1], or a distribution whose every draw lies in [0, 1]."""


def draw(
    value: float | UniformDist | NormalDist | ChoiceDist, n: int, rng: np.random.Generator
) -> np.ndarray:
    """(n,) float64 values of ``value``: the number itself ``n`` times (``rng`` untouched), or
    ``n`` independent draws of the distribution from ``rng``."""
    if isinstance(value, UniformDist):
        return rng.uniform(value.low, value.high, n)
    if isinstance(value, NormalDist):
        lo, hi = value.support
        return np.clip(rng.normal(value.mean, value.std, n), lo, hi)
    if isinstance(value, ChoiceDist):
        return np.asarray(value.values, dtype=np.float64)[rng.integers(0, len(value.values), n)]
    return np.full(n, float(value))


def largest(value: float | UniformDist | NormalDist | ChoiceDist) -> float:
    """The largest value ``value`` can take: the number itself or the top of the support."""
    return value.support[1] if is_random(value) else float(value)  # type: ignore[union-attr, arg-type]


def support(value: float | UniformDist | NormalDist | ChoiceDist) -> tuple[float, float]:
    """The smallest and largest value ``value`` can take (a number: itself twice)."""
    if is_random(value):
        return value.support  # type: ignore[union-attr]
    return (float(value), float(value))  # type: ignore[arg-type]


def describe(value: object) -> str:
    """A short text of a number or distribution: ``0.05``, ``uniform[0, 0.08]``."""
    if is_random(value):
        return str(value.describe())  # type: ignore[attr-defined]
    return f"{value:g}" if isinstance(value, float | int) else str(value)


__all__ = [
    "ChoiceDist",
    "Distribution",
    "FloatOrDist",
    "NonNegativeOrDist",
    "NormalDist",
    "PositiveOrDist",
    "ProbabilityOrDist",
    "SizeOrDist",
    "UniformDist",
    "describe",
    "draw",
    "is_random",
    "largest",
    "support",
]
