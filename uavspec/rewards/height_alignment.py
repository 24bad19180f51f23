"""Reward for flying at the target's height (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import height_offset
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import PositiveFloat


class HeightAlignmentConfig(RewardTermConfig):
    kind: Literal["height_alignment"] = "height_alignment"
    tolerance: PositiveFloat = Field(
        1.0, description="Height error [m] below which the reward is paid."
    )


@REWARD_TERMS.register("height_alignment")
class HeightAlignment(RewardTerm):
    """``r = 1 - |dz| / tolerance`` when ``|dz| < tolerance``, else ``0``, in [0, 1];
    ``dz = z - z_target`` [m] after the step."""

    Config = HeightAlignmentConfig
    config: HeightAlignmentConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        error = np.abs(height_offset(transition.after))
        return np.where(error < self.config.tolerance, 1.0 - error / self.config.tolerance, 0.0)
