"""Penalty for flying below a minimum height above the ground (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat


class BelowMinHeightConfig(RewardTermConfig):
    kind: Literal["below_min_height"] = "below_min_height"
    min_height: NonNegativeFloat = Field(1.0, description="Lowest allowed height above ground [m].")


@REWARD_TERMS.register("below_min_height")
class BelowMinHeight(RewardTerm):
    """``r = -1`` when ``z - ground < min_height`` [m] after the step, else ``0``."""

    Config = BelowMinHeightConfig
    config: BelowMinHeightConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        height = transition.after.body.position[:, 2] - self.scene.ground
        return np.where(height < self.config.min_height, -1.0, 0.0)
