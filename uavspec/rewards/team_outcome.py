"""End-of-game reward by the agent's team: a win, a loss or a tie."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.rewards._common import game_result
from uavspec.rewards.base import RewardTerm, RewardTermConfig
from uavspec.rewards.registry import REWARD_TERMS
from uavspec.sim.outcomes import TIE
from uavspec.sim.types import Transition
from uavspec.spec.base import Scalar


class TeamOutcomeConfig(RewardTermConfig):
    kind: Literal["team_outcome"] = "team_outcome"
    win: Scalar = Field(1.0, description="Value when the game's winner is the agent's team.")
    loss: Scalar = Field(-1.0, description="Value when another team wins.")
    tie: Scalar = Field(
        0.0, description="Value for a tie, or a game that ends with no winner (`all_ended`)."
    )


@REWARD_TERMS.register("team_outcome")
class TeamOutcome(RewardTerm):
    """On the step the game ends: ``r = win`` when its winner is the agent's team, ``r = loss``
    when another team wins, ``r = tie`` for a tie or no winner; ``r = 0`` while the game goes
    on (several agents only: it reads ``transition.game``). An agent out of play before the
    end earns nothing then (the game gives no reward after an agent's death step)."""

    Config = TeamOutcomeConfig
    config: TeamOutcomeConfig
    needs_game = True

    def __call__(self, transition: Transition) -> np.ndarray:
        game = game_result(transition, "team_outcome")
        ended = game.ended
        out = np.zeros(ended.shape[0], dtype=np.float64)
        if not ended.any():  # most steps: no game ends, nothing to compare
            return out
        rows = ended.nonzero()[0]
        winner = np.asarray(game.winner, dtype=object)[rows]
        c = self.config
        value = np.where(winner == game.team, c.win, c.loss)
        out[rows] = np.where((winner == TIE) | (winner == ""), c.tie, value)
        return out
