"""The time since the episode began (Chen et al. 2024's duration penalty)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class ElapsedTimeConfig(RewardTermConfig):
    kind: Literal["elapsed_time"] = "elapsed_time"


@REWARD_TERMS.register("elapsed_time")
class ElapsedTime(RewardTerm):
    """``r = step * control_period`` [s]: the time since the episode began, at the frame after
    the step (``0.1`` on the first step at 10 decisions per second). With weight -1 it is
    Chen et al. 2024 (Drones 8(8):365) Eq. 33, ``R_t = -duration``: a penalty that grows with
    the game's time, so the episode's sum grows quadratically in its length. Unlike
    ``time_penalty`` (a constant -1 every step, a linear sum)."""

    Config = ElapsedTimeConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        return transition.after.step.astype(np.float64) * transition.control_period
