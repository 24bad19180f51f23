"""Per-axis sign of closing on a body (Chen et al. 2024)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import between_offsets
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition
from uavspec.spec.base import PositiveFloat


class AxisClosingConfig(RewardTermConfig):
    kind: Literal["axis_closing"] = "axis_closing"
    between: tuple[str, str] = Field(
        description="The two bodies [a, b], a closing on b: `self` (this agent), `target`, or "
        "another agent's `name`."
    )
    value: PositiveFloat = Field(
        1.0, description="Paid per axis of closing (charged per axis of opening)."
    )


@REWARD_TERMS.register("axis_closing")
class AxisClosing(RewardTerm):
    """With ``d = p_b - p_a`` [m] and ``w = v_a - v_b`` [m/s] after the step
    (``between = [a, b]``): ``r = value * sum_i sign(d_i * w_i)``, ``i`` over x, y, z:
    ``+value`` per axis on which ``a`` closes on ``b`` (the relative velocity points along the
    offset), ``-value`` per axis on which it opens, ``0`` where ``d_i * w_i = 0``: so
    ``r`` lies in ``[-3 value, 3 value]``. Chen et al. 2024 (Drones 8(8):365), Eqs. 28-31."""

    Config = AxisClosingConfig
    config: AxisClosingConfig

    def __call__(self, transition: Transition) -> np.ndarray:
        d, w = between_offsets(transition.after, self.config.between, "axis_closing")
        return self.config.value * np.sum(np.sign(d * w), axis=1)
