"""Reward for closing on another body: an agent of the same game (pursuit), or the target."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim import _closing_kernel, _jit
from uavspec.sim.types import Frame, Transition
from uavspec.spec.base import PositiveFloat


class ClosingSpeedConfig(RewardTermConfig):
    kind: Literal["closing_speed"] = "closing_speed"
    other: str = Field(
        "target", description="The body closed on: another agent's `name`, or `target`."
    )
    max_speed: PositiveFloat = Field(
        10.0, description="Closing speed [m/s] that earns the full reward (+1 or -1)."
    )


def _other_position(frame: Frame, other: str) -> np.ndarray:
    """(N, 3) the position of the body ``other`` (an agent, or the target) in ``frame``."""
    if other == "target":
        return frame.target
    if frame.others is None or other not in frame.others:
        raise ValueError(f"closing_speed reads agent {other!r}, but the frame does not hold it")
    return frame.others[other].position


def _distance(frame: Frame, other: str) -> np.ndarray:
    return _norm(frame.body.position - _other_position(frame, other))


def _norm(d: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(d, axis=1)`` of (N, 3) offsets, the same sum in the same order, without
    numpy's cost of reducing a short axis."""
    return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])


@REWARD_TERMS.register("closing_speed")
class ClosingSpeed(RewardTerm):
    """``d = |p - p_other|`` [m] before (``d_{t-1}``) and after (``d_t``) the step, with
    ``p_other`` the position of the body ``other`` (an agent, or the target):
    ``r = clip((d_{t-1} - d_t) / (max_speed * control_period), -1, 1)``, positive when closing
    in (a pursuer's weight > 0), negative when falling back (an evader takes a weight < 0)."""

    Config = ClosingSpeedConfig
    config: ClosingSpeedConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        other = self.config.other
        before, after = transition.before, transition.after
        step_length = self.config.max_speed * transition.control_period
        if _jit.backend() == "numba":
            return _closing_kernel.closing_speed(
                _f64(before.body.position), _f64(_other_position(before, other)),
                _f64(after.body.position), _f64(_other_position(after, other)),
                float(step_length),
            )  # fmt: skip
        closing = _distance(before, other) - _distance(after, other)
        return np.clip(closing / step_length, -1.0, 1.0)


def _f64(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float64)
