"""Penalty for leaving the operational radius (quadrotor study, "Operational zone compliance")."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.spec.base import PositiveFloat


class LeaveRadiusConfig(RewardTermConfig):
    kind: Literal["leave_radius"] = "leave_radius"
    center: tuple[float, float] | None = Field(
        None, description="Centre (x, y) [m] of the allowed disc; default: the world's centre."
    )
    radius: PositiveFloat | None = Field(
        None,
        description="Operational radius [m]; default: the world radius (cylinder) or half the "
        "box's smaller side.",
    )


@REWARD_TERMS.register("leave_radius")
class LeaveRadius(RewardTerm):
    """``r = -1`` when ``|p_xy - center| > radius`` [m] after the step, else ``0``."""

    Config = LeaveRadiusConfig
    config: LeaveRadiusConfig

    def __init__(self, config: LeaveRadiusConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        if scene.world_shape != "cylinder":  # box or planar
            world_center = (0.5 * sum(scene.world_x), 0.5 * sum(scene.world_y))
            world_radius = 0.5 * min(
                scene.world_x[1] - scene.world_x[0], scene.world_y[1] - scene.world_y[0]
            )
        else:
            world_center, world_radius = scene.world_center, scene.world_radius
        center = config.center if config.center is not None else world_center
        self.center = np.asarray(center, dtype=np.float64)
        self.radius = float(config.radius if config.radius is not None else world_radius)

    def __call__(self, transition: Transition) -> np.ndarray:
        offset = transition.after.body.position[:, :2] - self.center
        return np.where(np.linalg.norm(offset, axis=1) > self.radius, -1.0, 0.0)
