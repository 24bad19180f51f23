"""Reward for stable flight (quadrotor study, Table 1 "Stable Flight Behavior")."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import PositiveFloat


class StableFlightConfig(RewardTermConfig):
    kind: Literal["stable_flight"] = "stable_flight"
    max_rate_deg: PositiveFloat = Field(
        60.0, description="Largest body angular rate |omega| [deg/s] that counts as stable."
    )
    max_acceleration: PositiveFloat = Field(
        3.0,
        description="Largest velocity change per second |v_t - v_{t-1}| / dt [m/s^2] that "
        "counts as smooth.",
    )
    max_action_change: PositiveFloat = Field(
        0.3,
        description="Largest change of any action channel |a_t - a_{t-1}| (action units, in "
        "[0, 2]) that counts as a gentle command (the energy criterion).",
    )


@REWARD_TERMS.register("stable_flight")
class StableFlight(RewardTerm):
    """``r = 1`` on every step where all three stability criteria hold, else ``0``:
    ``|omega_t| <= max_rate_deg`` (body rate after the step, in deg/s),
    ``|v_t - v_{t-1}| / dt <= max_acceleration`` (``dt`` the control period) and
    ``max_i |a_t,i - a_{t-1},i| <= max_action_change``.

    The paper's "additional reward for maintaining a smooth trajectory, minimizing abrupt
    attitude or velocity changes, and conserving energy", "activated continuously when
    stability-related criteria are satisfied" (Table 1); the criteria and thresholds are ours.
    """

    Config = StableFlightConfig
    config: StableFlightConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        c, before, after = self.config, transition.before, transition.after
        rate = np.degrees(np.linalg.norm(after.body.angular_velocity, axis=1))
        change = after.body.velocity - before.body.velocity
        acceleration = np.linalg.norm(change, axis=1) / transition.control_period
        jump = np.abs(after.action - before.action).max(axis=1, initial=0.0)
        stable = (
            (rate <= c.max_rate_deg)
            & (acceleration <= c.max_acceleration)
            & (jump <= c.max_action_change)
        )
        return np.where(stable, 1.0, 0.0)
