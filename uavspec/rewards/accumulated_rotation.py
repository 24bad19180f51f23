"""Penalty for excessive accumulated rotation over an episode (quadrotor study)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import wrap_angle, yaw
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.base import NonNegativeFloat


class AccumulatedRotationConfig(RewardTermConfig):
    kind: Literal["accumulated_rotation"] = "accumulated_rotation"
    limit_rad: NonNegativeFloat = Field(
        2.0 * np.pi, description="Total |yaw change| per episode [rad] tolerated without penalty."
    )
    source: Literal["attitude", "angular_velocity"] = Field(
        "attitude",
        description="Yaw change from the attitudes before/after the step, or from the body "
        "z rate times the control period.",
    )


@REWARD_TERMS.register("accumulated_rotation")
class AccumulatedRotation(RewardTerm):
    """Stateful: ``R_t = R_{t-1} + |dpsi_t|`` [rad] since the episode's reset, and
    ``r = -1`` on every step with ``R_t > limit_rad``, else ``0``.

    ``dpsi_t = wrap(psi_t - psi_{t-1})`` from the body attitudes (``source: attitude``) or
    ``omega_z * control_period`` (``source: angular_velocity``, body rate after the step).
    """

    Config = AccumulatedRotationConfig
    config: AccumulatedRotationConfig

    def __init__(self, config: AccumulatedRotationConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.total = np.zeros(0)  # (N,) rad, sized on the first reset or call

    def reset(self, num_envs: int, mask: np.ndarray) -> None:
        if self.total.shape != (num_envs,):
            self.total = np.zeros(num_envs)
        self.total[mask] = 0.0

    def __call__(self, transition: Transition) -> np.ndarray:
        n = transition.after.step.shape[0]
        if self.total.shape != (n,):
            self.total = np.zeros(n)
        if self.config.source == "attitude":
            change = wrap_angle(yaw(transition.after) - yaw(transition.before))
        else:
            change = transition.after.body.angular_velocity[:, 2] * transition.control_period
        self.total = self.total + np.abs(change)
        return np.where(self.total > self.config.limit_rad, -1.0, 0.0)
