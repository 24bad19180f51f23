"""Penalty for running out of time (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards._common import event_penalty
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class TimeoutConfig(RewardTermConfig):
    kind: Literal["timeout"] = "timeout"


@REWARD_TERMS.register("timeout")
class Timeout(RewardTerm):
    """``r = -1`` when the step limit ends the episode (``events.truncated``: timeout without a
    terminating event on the same step), else ``0``."""

    Config = TimeoutConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        return event_penalty(transition.events.truncated)
