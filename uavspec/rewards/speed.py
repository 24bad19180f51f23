"""Penalty for flying faster than a speed limit."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import NonNegativeFloat, PositiveFloat


class SpeedConfig(RewardTermConfig):
    kind: Literal["speed"] = "speed"
    limit: NonNegativeFloat = Field(5.0, description="Speed [m/s] tolerated without penalty.")
    scale: PositiveFloat = Field(1.0, description="Excess speed [m/s] that costs 1.")


@REWARD_TERMS.register("speed")
class Speed(RewardTerm):
    """``r = -max(|v| - limit, 0) / scale`` for the body speed ``|v|`` [m/s] after the step."""

    Config = SpeedConfig
    config: SpeedConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        speed = np.linalg.norm(transition.after.body.velocity, axis=1)
        return -np.maximum(speed - self.config.limit, 0.0) / self.config.scale
