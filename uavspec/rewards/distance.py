"""Dense distance-to-target shaping (linear penalty or exponential reward)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import target_distance
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.base import PositiveFloat


class DistanceConfig(RewardTermConfig):
    kind: Literal["distance"] = "distance"
    shape: Literal["linear", "exponential"] = Field(
        "linear", description="-d/scale (linear penalty) or exp(-d/scale) (reward in (0, 1])."
    )
    scale: PositiveFloat | None = Field(
        None, description="Length scale [m]; default: the world's horizontal extent."
    )


@REWARD_TERMS.register("distance")
class Distance(RewardTerm):
    """``d = |p - target|`` [m] after the step; ``r = -d / scale`` (``shape: linear``) or
    ``r = exp(-d / scale)`` (``shape: exponential``)."""

    Config = DistanceConfig
    config: DistanceConfig

    def __init__(self, config: DistanceConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.scale = float(config.scale if config.scale is not None else scene.horizontal_extent)

    def __call__(self, transition: Transition) -> np.ndarray:
        d = target_distance(transition.after) / self.scale
        return -d if self.config.shape == "linear" else np.exp(-d)
