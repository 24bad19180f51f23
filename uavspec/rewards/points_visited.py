"""A search task's reward: points of interest visited on the step (Källström & Heintz 2020,
the reconnaissance: 50 per point)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class PointsVisitedConfig(RewardTermConfig):
    kind: Literal["points_visited"] = "points_visited"
    by: Literal["any", "self"] = Field(
        "any",
        description="Count the points first visited on the step by any agent of the game (a "
        "shared reward), or by this agent only.",
    )


@REWARD_TERMS.register("points_visited")
class PointsVisited(RewardTerm):
    """``r = k``, the number of points of interest (``scenario.points``) first visited on the
    step: by any agent (``by: any``) or by this one (``by: self``). Each point pays once per
    episode (twice to two agents that reach it on the same step with ``by: self``)."""

    Config = PointsVisitedConfig
    config: PointsVisitedConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        after = transition.after
        counts = after.new_points if self.config.by == "any" else after.own_new_points
        if counts is None:
            raise ValueError(
                "reward term 'points_visited' reads the points of interest, which a game with "
                "scenario.points has; this frame has none"
            )
        return np.asarray(counts, dtype=np.float64)
