"""Distributions of one number: validation, the field bounds they must respect, seeded draws."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import TypeAdapter, ValidationError

from uavspec.commands._options import parse_overrides
from uavspec.spec.distributions import (
    ChoiceDist,
    NonNegativeOrDist,
    NormalDist,
    PositiveOrDist,
    ProbabilityOrDist,
    SizeOrDist,
    UniformDist,
    describe,
    draw,
)
from uavspec.spec.loader import load_spec

NON_NEGATIVE = TypeAdapter(NonNegativeOrDist)
PROBABILITY = TypeAdapter(ProbabilityOrDist)
POSITIVE = TypeAdapter(PositiveOrDist)
SIZE = TypeAdapter(SizeOrDist)


def test_a_number_stays_a_number_and_a_mapping_becomes_a_distribution() -> None:
    assert NON_NEGATIVE.validate_python(0.05) == 0.05
    assert isinstance(NON_NEGATIVE.validate_python(0), float)
    value = NON_NEGATIVE.validate_python({"dist": "uniform", "low": 0, "high": 0.1})
    assert value == UniformDist(low=0.0, high=0.1)
    value = PROBABILITY.validate_python({"dist": "choice", "values": [0, 0.5]})
    assert value == ChoiceDist(values=[0.0, 0.5])


@pytest.mark.parametrize(
    ("adapter", "value", "text"),
    [
        (NON_NEGATIVE, {"dist": "uniform", "low": -0.1, "high": 0.1}, "must be >= 0"),
        (NON_NEGATIVE, {"dist": "normal", "mean": 0.1, "std": 0.1}, "clip it"),
        (NON_NEGATIVE, {"dist": "choice", "values": [0.1, -0.2]}, "must be >= 0"),
        (PROBABILITY, {"dist": "uniform", "low": 0.0, "high": 1.5}, "<= 1"),
        (PROBABILITY, {"dist": "normal", "mean": 0.5, "std": 1, "low": 0}, "<= 1"),
        (POSITIVE, {"dist": "uniform", "low": 0.0, "high": 1.0}, "must be > 0"),
        (SIZE, {"dist": "normal", "mean": 1.0, "std": 0.2, "low": 0.2}, "needs a largest"),
        (SIZE, {"dist": "choice", "values": [0.5, 0.0]}, "must be > 0"),
        (NON_NEGATIVE, {"dist": "uniform", "low": 0.2, "high": 0.1}, "low must be <= high"),
        (NON_NEGATIVE, {"dist": "normal", "mean": 0, "std": -1, "low": 0}, "greater than"),
        (NON_NEGATIVE, {"dist": "uniform", "low": 0, "high": math.inf}, "finite"),
        (NON_NEGATIVE, {"dist": "choice", "values": []}, "at least 1"),
        (NON_NEGATIVE, {"dist": "uniform", "low": 0, "high": 1, "mean": 0}, "Extra inputs"),
        (NON_NEGATIVE, {"dist": "beta", "low": 0, "high": 1}, "does not match"),
        (NON_NEGATIVE, math.nan, "finite"),
        (NON_NEGATIVE, -0.5, "greater than or equal"),
    ],
)
def test_invalid_distributions_are_refused(adapter: TypeAdapter, value: object, text: str) -> None:
    with pytest.raises(ValidationError, match=text):
        adapter.validate_python(value)


def test_a_clipped_normal_within_the_bounds_is_accepted() -> None:
    value = PROBABILITY.validate_python(
        {"dist": "normal", "mean": 0.1, "std": 0.5, "low": 0, "high": 1}
    )
    assert isinstance(value, NormalDist)
    assert describe(value) == "normal(mean 0.1, std 0.5) clipped to [0, 1]"


def test_a_number_is_drawn_as_itself_without_touching_the_generator() -> None:
    rng = np.random.default_rng(1)
    before = rng.bit_generator.state
    np.testing.assert_array_equal(draw(0.25, 4, rng), np.full(4, 0.25))
    assert rng.bit_generator.state == before


@pytest.mark.parametrize(
    "dist",
    [
        UniformDist(low=0.02, high=0.08),
        NormalDist(mean=0.05, std=0.05, low=0.0, high=0.1),
        ChoiceDist(values=[0.0, 0.05, 0.1]),
    ],
)
def test_draws_are_seeded_and_stay_within_the_support(dist: object) -> None:
    a = draw(dist, 5000, np.random.default_rng(7))  # type: ignore[arg-type]
    b = draw(dist, 5000, np.random.default_rng(7))  # type: ignore[arg-type]
    c = draw(dist, 5000, np.random.default_rng(8))  # type: ignore[arg-type]
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    low, high = dist.support  # type: ignore[attr-defined]
    assert a.shape == (5000,) and a.min() >= low and a.max() <= high
    assert a.std() > 0.01  # really random, not one value


def test_draw_statistics() -> None:
    rng = np.random.default_rng(3)
    u = draw(UniformDist(low=1.0, high=3.0), 20000, rng)
    assert abs(u.mean() - 2.0) < 0.03 and abs(u.std() - 2 / math.sqrt(12)) < 0.02
    clipped = draw(NormalDist(mean=0.0, std=1.0, low=0.0), 20000, rng)
    assert abs((clipped == 0.0).mean() - 0.5) < 0.02  # half the mass sits on the clip
    values = draw(ChoiceDist(values=[0.0, 0.05, 0.1]), 30000, rng)
    counts = [(values == v).sum() for v in (0.0, 0.05, 0.1)]
    assert sum(counts) == 30000 and min(counts) > 9500


def test_set_takes_a_number_or_a_distribution() -> None:
    spec = load_spec("specs/quickstart.yaml", parse_overrides(["sensors.0.noise_std=0.05"]))
    assert spec.sensors[0].noise_std == 0.05
    text = "sensors.0.noise_std={dist: uniform, low: 0, high: 0.1}"
    spec = load_spec("specs/quickstart.yaml", parse_overrides([text]))
    assert spec.sensors[0].noise_std == UniformDist(low=0.0, high=0.1)
    # a dumped spec validates again (curriculum stages re-validate model dumps)
    data = spec.model_dump(mode="json", exclude_none=True)
    assert data["sensors"][0]["noise_std"] == {"dist": "uniform", "low": 0.0, "high": 0.1}
