"""Penalty for hitting the ground (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards._common import event_penalty
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class GroundCollisionConfig(RewardTermConfig):
    kind: Literal["ground_collision"] = "ground_collision"


@REWARD_TERMS.register("ground_collision")
class GroundCollision(RewardTerm):
    """``r = -1`` on ``events.crash_ground``, else ``0``."""

    Config = GroundCollisionConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        return event_penalty(transition.events.crash_ground)
