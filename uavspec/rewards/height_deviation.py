"""Penalty for being far from the target's height (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import height_offset
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat, PositiveFloat


class HeightDeviationConfig(RewardTermConfig):
    kind: Literal["height_deviation"] = "height_deviation"
    threshold: NonNegativeFloat = Field(
        2.0, description="Height error [m] tolerated without penalty."
    )
    scale: PositiveFloat = Field(
        5.0, description="Excess height error [m] at which the penalty saturates at -1."
    )


@REWARD_TERMS.register("height_deviation")
class HeightDeviation(RewardTerm):
    """``r = -min((|dz| - threshold) / scale, 1)`` when ``|dz| > threshold``, else ``0``,
    in [-1, 0]; ``dz = z - z_target`` [m] after the step."""

    Config = HeightDeviationConfig
    config: HeightDeviationConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        excess = np.abs(height_offset(transition.after)) - self.config.threshold
        return np.where(excess > 0.0, -np.minimum(excess / self.config.scale, 1.0), 0.0)
