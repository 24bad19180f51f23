"""Penalty for leaving the world."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards._common import event_penalty
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class OutOfBoundsConfig(RewardTermConfig):
    kind: Literal["out_of_bounds"] = "out_of_bounds"


@REWARD_TERMS.register("out_of_bounds")
class OutOfBounds(RewardTerm):
    """``r = -1`` on ``events.out_of_bounds``, else ``0``."""

    Config = OutOfBoundsConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        return event_penalty(transition.events.out_of_bounds)
