"""Pointing a sensor cone (an escort's jammer) at two bodies at once (Källström & Heintz 2020,
Eqs. 12-14)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import SELF, body_at, other_agent
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.rotation import quat_to_matrix
from uavspec.sim.types import Transition


class JammerAlignmentConfig(RewardTermConfig):
    kind: Literal["jammer_alignment"] = "jammer_alignment"
    between: tuple[str, str] = Field(
        description="The two bodies the cone must hold (`target`, or agents' `name`s), e.g. "
        "[strike, target]."
    )
    fov_deg: float = Field(60.0, gt=0, le=360, description="Full opening angle of the cone [deg].")
    by: str = Field(
        SELF,
        description="Who carries the cone: `self` (this agent) or another agent's `name` (a "
        "reward shared by every agent).",
        exclude_if=lambda value: value == SELF,  # specs without it dump (and hash) as before
    )


@REWARD_TERMS.register("jammer_alignment")
class JammerAlignment(RewardTerm):
    """With the cone along the body x axis (the nose) of ``by`` (this agent by default), ``delta_b`` the angle [rad]
    between that axis and the direction to each body ``b`` of ``between`` and ``fov`` =
    ``fov_deg`` in radians (the full opening angle):
    ``r = (fov - delta_1 - delta_2) / fov`` when both bodies are inside the cone
    (``delta_b <= fov / 2``), else 0; in [0, 1]. Weight 0.5 is the paper's ``r_align``
    (Källström & Heintz 2020, Eqs. 12-14, jammer FOV 60 deg). A body at the agent's own
    position counts as on the axis."""

    Config = JammerAlignmentConfig
    config: JammerAlignmentConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        frame = transition.after
        own, _ = body_at(frame, self.config.by, "jammer_alignment")
        carrier = (
            frame.body
            if self.config.by == SELF
            else other_agent(frame, self.config.by, "jammer_alignment")
        )
        axis = quat_to_matrix(carrier.attitude)[:, :, 0]  # body x in the world, (N, 3)
        fov = math.radians(self.config.fov_deg)
        total = np.zeros(own.shape[0])
        inside = np.ones(own.shape[0], dtype=bool)
        for name in self.config.between:
            where, _ = body_at(frame, name, "jammer_alignment")
            delta = _angle(axis, where - own)
            total += delta
            inside &= delta <= fov / 2
        return np.where(inside, (fov - total) / fov, 0.0)


def _angle(axis: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """(N,) angle [rad] between unit ``axis`` and ``direction`` (0 for a zero direction)."""
    length = np.sqrt(np.sum(direction * direction, axis=1))
    cos = np.divide(np.sum(axis * direction, axis=1), length, out=np.ones_like(length),
                    where=length > 0)  # fmt: skip
    return np.arccos(np.clip(cos, -1.0, 1.0))
