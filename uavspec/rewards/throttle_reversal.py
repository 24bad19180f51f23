"""Penalty for rapid throttle reversals (quadrotor study, Table 1 "Flight efficiency")."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import channel_index
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.base import NonNegativeFloat


class ThrottleReversalConfig(RewardTermConfig):
    kind: Literal["throttle_reversal"] = "throttle_reversal"
    channel: str = Field("throttle", description="Action channel treated as the throttle.")
    threshold: NonNegativeFloat = Field(
        0.5, description="Smallest jump |a_t - a_{t-1}| (action units, in [0, 2]) that counts."
    )


@REWARD_TERMS.register("throttle_reversal")
class ThrottleReversal(RewardTerm):
    """``r = -|a_t - a_{t-1}|`` when the throttle channel changes sign (``a_t * a_{t-1} < 0``)
    with a jump ``|a_t - a_{t-1}| > threshold``, else ``0``. ``a`` is in [-1, 1], so r >= -2."""

    Config = ThrottleReversalConfig
    config: ThrottleReversalConfig

    def __init__(self, config: ThrottleReversalConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.index = channel_index(scene, config.channel, self.name)

    def __call__(self, transition: Transition) -> np.ndarray:
        previous = transition.before.action[:, self.index].astype(np.float64)
        current = transition.after.action[:, self.index].astype(np.float64)
        jump = np.abs(current - previous)
        reversal = (current * previous < 0.0) & (jump > self.config.threshold)
        return np.where(reversal, -jump, 0.0)
