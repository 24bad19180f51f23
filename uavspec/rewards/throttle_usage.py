"""Penalty for throttle usage, a proxy for energy (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import channel_index
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition


class ThrottleUsageConfig(RewardTermConfig):
    kind: Literal["throttle_usage"] = "throttle_usage"
    channel: str = Field("throttle", description="Action channel treated as the throttle.")
    shape: Literal["abs", "square"] = Field(
        "abs", description="Penalise |a| (abs) or a^2 (square) of the throttle command."
    )


@REWARD_TERMS.register("throttle_usage")
class ThrottleUsage(RewardTerm):
    """``r = -|a_t|`` (``shape: abs``) or ``r = -a_t^2`` (``shape: square``) of the throttle
    channel's last command ``a_t`` in [-1, 1] (0 is the neutral, hover command); r in [-1, 0]."""

    Config = ThrottleUsageConfig
    config: ThrottleUsageConfig

    def __init__(self, config: ThrottleUsageConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.index = channel_index(scene, config.channel, self.name)

    def __call__(self, transition: Transition) -> np.ndarray:
        a = transition.after.action[:, self.index].astype(np.float64)
        return -np.abs(a) if self.config.shape == "abs" else -(a * a)
