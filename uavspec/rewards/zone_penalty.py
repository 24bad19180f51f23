"""Penalty for being inside (or, with a margin, near) a zone of a planar world."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import SceneInfo, Transition
from uavspec.sim.zones import contains, signed_distance
from uavspec.spec.base import NonNegativeFloat


class ZonePenaltyConfig(RewardTermConfig):
    kind: Literal["zone_penalty"] = "zone_penalty"
    zones: list[str] | None = Field(
        None, min_length=1, description="Names of `scenario.zones` it charges; default: every zone."
    )
    margin: NonNegativeFloat = Field(
        0.0,
        description="Width [m] of a band outside each zone over which the penalty ramps up "
        "linearly to its full value at the boundary; 0: inside only.",
    )


@REWARD_TERMS.register("zone_penalty")
class ZonePenalty(RewardTerm):
    """``r = -max_z clip(1 - s_z / margin, 0, 1)`` with ``s_z`` the signed distance [m] of the
    position after the step to zone ``z``'s boundary (negative inside); with ``margin = 0``,
    ``r = -1`` inside any of ``zones`` and ``0`` outside. Planar worlds with
    ``scenario.zones`` (a spec without any is refused at load time; ``r = 0`` without)."""

    Config = ZonePenaltyConfig
    config: ZonePenaltyConfig

    def __init__(self, config: ZonePenaltyConfig, scene: SceneInfo) -> None:
        super().__init__(config, scene)
        self.chosen = scene.zones.indices(config.zones)

    def __call__(self, transition: Transition) -> np.ndarray:
        p = transition.after.body.position[:, :2]
        if len(self.chosen) == 0:
            return np.zeros(p.shape[0])
        if self.config.margin == 0.0:
            return -contains(self.scene.zones, p)[:, self.chosen].any(axis=1).astype(np.float64)
        s = signed_distance(self.scene.zones, p)[:, self.chosen]
        return -np.clip(1.0 - s / self.config.margin, 0.0, 1.0).max(axis=1)
