"""One-off reward when the game ends by a named outcome (a capture; a collision, ...)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import game_result
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.types import Transition


class CaptureConfig(RewardTermConfig):
    kind: Literal["capture"] = "capture"
    outcome: str = Field(
        description="The name of the game outcome that pays (an entry of `outcomes`, e.g. "
        "`capture`, or `eliminated`); the capturer takes a weight > 0, the captured < 0."
    )


@REWARD_TERMS.register("capture")
class Capture(RewardTerm):
    """``r = 1`` on the step where the game ends by the outcome named ``outcome``, else
    ``r = 0`` (several agents only: it reads ``transition.game``)."""

    Config = CaptureConfig
    config: CaptureConfig
    needs_game = True

    def __call__(self, transition: Transition) -> np.ndarray:
        game = game_result(transition, "capture")
        return (np.asarray(game.outcome) == self.config.outcome).astype(np.float64)
