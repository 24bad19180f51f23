"""Reward for getting closer to the target (quadrotor study, Table 1 "Approach target")."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import target_distance
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim._ufunc import clip
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat, PositiveFloat


class ApproachTargetConfig(RewardTermConfig):
    kind: Literal["approach_target"] = "approach_target"
    mode: Literal["indicator", "progress"] = Field(
        "indicator", description="1 on any approach (indicator) or the approach speed (progress)."
    )
    epsilon: NonNegativeFloat = Field(
        0.0, description="Distance decrease [m] a step must exceed to count (indicator mode)."
    )
    max_speed: PositiveFloat = Field(
        6.0, description="Closing speed [m/s] that earns the full reward (progress mode)."
    )


@REWARD_TERMS.register("approach_target")
class ApproachTarget(RewardTerm):
    """``d = |p - target|`` [m] before (``d_{t-1}``) and after (``d_t``) the step.

    indicator: ``r = 1`` if ``d_t < d_{t-1} - epsilon`` else ``0``;
    progress:  ``r = clip((d_{t-1} - d_t) / (max_speed * control_period), 0, 1)``.
    """

    Config = ApproachTargetConfig
    config: ApproachTargetConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        closing = target_distance(transition.before) - target_distance(transition.after)
        if self.config.mode == "indicator":
            return np.where(closing > self.config.epsilon, 1.0, 0.0)
        step_length = self.config.max_speed * transition.control_period
        return clip(closing / step_length, 0.0, 1.0)  # np.clip's numbers
