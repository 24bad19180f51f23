"""Penalty for entering an obstacle's proximity zone (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards._common import event_penalty
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class ObstacleTriggerConfig(RewardTermConfig):
    kind: Literal["obstacle_trigger"] = "obstacle_trigger"


@REWARD_TERMS.register("obstacle_trigger")
class ObstacleTrigger(RewardTerm):
    """``r = -1`` on every step ``events.obstacle_trigger`` holds (inside an obstacle's
    ``trigger_margin`` without touching it), else ``0``."""

    Config = ObstacleTriggerConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        return event_penalty(transition.events.obstacle_trigger)
