"""Exploration schedules: pure functions of the training progress (torch-free)."""

from __future__ import annotations

from typing import Literal

Schedule = Literal["fixed", "linear", "exponential"]


def scheduled_value(schedule: Schedule, start: float, final: float, fraction: float) -> float:
    """The value at progress ``fraction`` in [0, 1] (clipped).

    fixed: ``start``; linear: ``start + (final - start) f``;
    exponential: ``start (final / start) ** f`` (a constant decay rate per step).
    """
    f = min(max(fraction, 0.0), 1.0)
    if schedule == "fixed":
        return start
    if schedule == "linear":
        return start + (final - start) * f
    return float(start * (final / start) ** f)
