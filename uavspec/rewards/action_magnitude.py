"""Control-effort penalty on the applied action."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class ActionMagnitudeConfig(RewardTermConfig):
    kind: Literal["action_magnitude"] = "action_magnitude"


@REWARD_TERMS.register("action_magnitude")
class ActionMagnitude(RewardTerm):
    """``r = -||a_t||^2 / A`` for the applied action ``a_t`` in [-1, 1]^A; r in [-1, 0]."""

    Config = ActionMagnitudeConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        a = transition.after.action.astype(np.float64)
        return -np.mean(a * a, axis=1) if a.shape[1] else np.zeros(a.shape[0])
