"""Large reward for reaching the target, larger the sooner (quadrotor study, "Mission complete")."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim._ufunc import clip
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat


class TargetReachedConfig(RewardTermConfig):
    kind: Literal["target_reached"] = "target_reached"
    time_bonus: NonNegativeFloat = Field(
        1.0, description="Extra reward (unitless, before weight) for succeeding at step 0."
    )


@REWARD_TERMS.register("target_reached")
class TargetReached(RewardTerm):
    """``r = 1 + time_bonus * (1 - step / max_steps)`` on ``events.success``, else ``0``;
    ``step`` counts decision steps since reset (after this one), so faster = larger."""

    Config = TargetReachedConfig
    config: TargetReachedConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        if not np.count_nonzero(transition.events.success):  # np.where's zeros
            return np.zeros(transition.events.success.shape)
        remaining = 1.0 - clip(transition.after.step / transition.max_steps, 0.0, 1.0)
        value = 1.0 + self.config.time_bonus * remaining
        return np.where(transition.events.success, value, 0.0)
