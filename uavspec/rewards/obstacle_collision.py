"""Penalty for hitting an obstacle (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards._common import event_penalty
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class ObstacleCollisionConfig(RewardTermConfig):
    kind: Literal["obstacle_collision"] = "obstacle_collision"


@REWARD_TERMS.register("obstacle_collision")
class ObstacleCollision(RewardTerm):
    """``r = -1`` on ``events.crash_obstacle``, else ``0``."""

    Config = ObstacleCollisionConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        return event_penalty(transition.events.crash_obstacle)
