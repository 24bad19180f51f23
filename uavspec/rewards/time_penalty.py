"""A constant charge per decision step."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class TimePenaltyConfig(RewardTermConfig):
    kind: Literal["time_penalty"] = "time_penalty"


@REWARD_TERMS.register("time_penalty")
class TimePenalty(RewardTerm):
    """``r = -1`` every step (scale it with ``weight``): finishing sooner pays."""

    Config = TimePenaltyConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        out = np.empty(transition.after.step.shape)  # np.full's array, without its wrapper
        out.fill(-1.0)
        return out
