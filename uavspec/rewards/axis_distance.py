"""Per-axis (Manhattan) distance between two bodies (Chen et al. 2024)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import between_offsets
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import PositiveFloat


class AxisDistanceConfig(RewardTermConfig):
    kind: Literal["axis_distance"] = "axis_distance"
    between: tuple[str, str] = Field(
        description="The two bodies [a, b]: `self` (this agent), `target`, or another agent's "
        "`name`."
    )
    scale: PositiveFloat = Field(1.0, description="Length [m] that maps to 1.")


@REWARD_TERMS.register("axis_distance")
class AxisDistance(RewardTerm):
    """With ``d = p_b - p_a`` [m] after the step (``between = [a, b]``):
    ``r = sum_i |d_i| / scale``, ``i`` over x, y, z, the Manhattan distance; weight -1 makes it a penalty (closing pays), +1 a reward for
    keeping away. Chen et al. 2024 (Drones 8(8):365), Eqs. 37-40."""

    Config = AxisDistanceConfig
    config: AxisDistanceConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        d, _ = between_offsets(transition.after, self.config.between, "axis_distance")
        return np.sum(np.abs(d), axis=1) / self.config.scale
