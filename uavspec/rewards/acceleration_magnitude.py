"""A charge on the aircraft's acceleration (Chen et al. 2024's energy term)."""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class AccelerationMagnitudeConfig(RewardTermConfig):
    kind: Literal["acceleration_magnitude"] = "acceleration_magnitude"
    norm: Literal["l1", "l2"] = Field(
        "l1", description="l1: the sum of |a_i| over x, y, z (the paper's); l2: |a|."
    )


@REWARD_TERMS.register("acceleration_magnitude")
class AccelerationMagnitude(RewardTerm):
    """``r = |a_x| + |a_y| + |a_z|`` (``norm: l1``) or ``r = |a|`` (``norm: l2``) [m/s^2], with
    ``a`` the mean world acceleration over the step, ``(v_t - v_{t-1}) / control_period``
    (:attr:`~uavspec.sim.types.BodyState.acceleration`, 0 after a reset). Chen et al. 2024
    (Drones 8(8):365) Eq. 34 charges it with weight -0.1. The one-agent simulator computes
    accelerations for it (``reads_acceleration``)."""

    Config = AccelerationMagnitudeConfig
    config: AccelerationMagnitudeConfig
    reads_acceleration: ClassVar[bool] = True

    def __call__(self, transition: Transition) -> np.ndarray:
        a = transition.after.body.acceleration
        if a is None:
            raise ValueError(
                "acceleration_magnitude reads the acceleration, which the frames of the world "
                "(uavspec.sim.world) and the one-agent simulator carry when a term or sensor "
                "reads it; this frame has none"
            )
        if self.config.norm == "l1":
            return np.sum(np.abs(a), axis=1)
        return np.linalg.norm(a, axis=1)
