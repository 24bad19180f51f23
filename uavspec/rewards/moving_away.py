"""Penalty for moving away from the target (quadrotor study, Table 1 "Deviation from target")."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import target_distance
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat, PositiveFloat


class MovingAwayConfig(RewardTermConfig):
    kind: Literal["moving_away"] = "moving_away"
    mode: Literal["indicator", "progress"] = Field(
        "indicator", description="-1 on any retreat (indicator) or the retreat speed (progress)."
    )
    epsilon: NonNegativeFloat = Field(
        0.0, description="Distance increase [m] a step must exceed to count (indicator mode)."
    )
    max_speed: PositiveFloat = Field(
        6.0, description="Opening speed [m/s] that earns the full penalty (progress mode)."
    )


@REWARD_TERMS.register("moving_away")
class MovingAway(RewardTerm):
    """``d = |p - target|`` [m] before (``d_{t-1}``) and after (``d_t``) the step.

    indicator: ``r = -1`` if ``d_t > d_{t-1} + epsilon`` else ``0``;
    progress:  ``r = -clip((d_t - d_{t-1}) / (max_speed * control_period), 0, 1)``.
    """

    Config = MovingAwayConfig
    config: MovingAwayConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        opening = target_distance(transition.after) - target_distance(transition.before)
        if self.config.mode == "indicator":
            return np.where(opening > self.config.epsilon, -1.0, 0.0)
        step_length = self.config.max_speed * transition.control_period
        return -np.clip(opening / step_length, 0.0, 1.0)
