"""Smoothness penalty on the change of the applied action."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class ActionRateConfig(RewardTermConfig):
    kind: Literal["action_rate"] = "action_rate"


@REWARD_TERMS.register("action_rate")
class ActionRate(RewardTerm):
    """``r = -||a_t - a_{t-1}||^2 / A`` for actions in [-1, 1]^A; r in [-4, 0]. After a reset
    ``a_{t-1} = 0`` (the frame's action is zero), so the first step pays for its own action."""

    Config = ActionRateConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        change = transition.after.action.astype(np.float64) - transition.before.action
        return -np.mean(change * change, axis=1) if change.shape[1] else np.zeros(change.shape[0])
