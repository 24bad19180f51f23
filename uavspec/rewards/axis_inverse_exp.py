"""Per-axis inverse-exponential proximity reward between two bodies (Chen et al. 2024)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import between_offsets
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import PositiveFloat, Scalar


class AxisInverseExpConfig(RewardTermConfig):
    kind: Literal["axis_inverse_exp"] = "axis_inverse_exp"
    between: tuple[str, str] = Field(
        description="The two bodies [a, b]: `self` (this agent), `target`, or another agent's "
        "`name`."
    )
    shift: Scalar = Field(
        0.0, description="Subtracted per axis (Chen et al. 2024 Eqs. 24-25: 1; Eqs. 26-27: 0)."
    )
    min_offset: PositiveFloat = Field(
        0.5,
        description="Floor [m] on each |d_i|, so the reward stays finite when the bodies share a "
        "coordinate (e.g. equal start heights); default: the game's per-axis capture bound.",
    )


@REWARD_TERMS.register("axis_inverse_exp")
class AxisInverseExp(RewardTerm):
    """With ``d = p_b - p_a`` [m] after the step (``between = [a, b]``):
    ``r = sum_i [exp(1 / max(|d_i|, min_offset)) - shift]``, ``i`` over x, y, z; large when
    the bodies are close on an axis (at most ``3 (exp(1 / min_offset) - shift)``).

    Chen et al. 2024 (Drones 8(8):365), Eqs. 24-27: the paper's garbled "exp 1 P_i 1" is read
    as ``exp(1 / |P_i|) - 1``, i.e. ``shift: 1`` (Eqs. 24-25), and Eqs. 26-27 as
    ``exp(1 / |P_i|)`` with ``shift: 0`` and weight -1 (a penalty). ``min_offset`` floors
    ``|d_i|`` so the value stays finite where the bodies share a coordinate."""

    Config = AxisInverseExpConfig
    config: AxisInverseExpConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        d, _ = between_offsets(transition.after, self.config.between, "axis_inverse_exp")
        floored = np.maximum(np.abs(d), self.config.min_offset)
        return np.sum(np.exp(1.0 / floored) - self.config.shift, axis=1)
