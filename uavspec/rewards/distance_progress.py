"""Potential-based shaping on a distance: how much closer two bodies came in the step
(Källström & Heintz 2020, Eq. 9)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import between_offsets
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import PositiveFloat


class DistanceProgressConfig(RewardTermConfig):
    kind: Literal["distance_progress"] = "distance_progress"
    between: tuple[str, str] = Field(
        ("self", "target"),
        description="The two bodies [a, b]: `self` (this agent), `target`, or another agent's "
        "`name`.",
    )
    scale: PositiveFloat = Field(
        1000.0, description="Length [m] that maps to 1 (the paper's distances are in km)."
    )


@REWARD_TERMS.register("distance_progress")
class DistanceProgress(RewardTerm):
    """``r = (d_{t-1} - d_t) / scale`` with ``d = |p_b - p_a|`` [m] before and after the step
    (``between = [a, b]``),
    unclipped (a potential difference: it sums to the total approach over an episode).
    Källström & Heintz 2020, Eq. 9: ``r_tgt = d_tgt(t-1) - d_tgt(t)`` [km]. Unlike
    ``closing_speed`` (clipped, normalised by a speed) and ``approach_target``."""

    Config = DistanceProgressConfig
    config: DistanceProgressConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        between = self.config.between
        before, _ = between_offsets(transition.before, between, "distance_progress")
        after, _ = between_offsets(transition.after, between, "distance_progress")
        d0 = np.sqrt(np.sum(before * before, axis=1))
        d1 = np.sqrt(np.sum(after * after, axis=1))
        return (d0 - d1) / self.config.scale
