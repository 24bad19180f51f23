"""Tests of a team policy or a rule algorithm against named opponents (Table 2's rows).

Every test plays red against opponents spread evenly over the games (a panel of 50 variants
over 1000 games: 20 each); a row reports, per game, the win, the losses and kills and the score,
so intervals can resample opponents and then games.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from uavspec.algos.common.entity_nets import EntityActorCritic
from uavspec.fleet.env import BatchedFleet
from uavspec.selfplay.opponents import Opponent, PolicyOpponent, ScriptOpponent, script_opponents
from uavspec.selfplay.play import GameResults, play_games
from uavspec.selfplay.pools import spread
from uavspec.selfplay.scripts import panel_variants, script_named
from uavspec.selfplay.spec import FleetStudy

TABLE_FIELDS = ("fighters_lost", "ships_lost", "units_destroyed", "ships_destroyed", "score", "win")
"""Table 2's rows, per game, for red: losses, kills, the score and the win (1 / 0.5 / 0)."""


@dataclass(frozen=True)
class TestedGames:
    """Red's per-game results against ``opponents`` (one name per game)."""

    opponents: list[str]
    results: GameResults

    def per_game(self) -> dict[str, np.ndarray]:
        """Table 2's fields for red, one value per game."""
        outcome = self.results.outcome_for(0)
        stats = self.results.stats
        return {
            "fighters_lost": stats["fighters_lost"][:, 0].astype(float),
            "ships_lost": stats["ships_lost"][:, 0].astype(float),
            "units_destroyed": stats["units_destroyed"][:, 0].astype(float),
            "ships_destroyed": stats["ships_destroyed"][:, 0].astype(float),
            "score": self.results.score[:, 0].astype(float),
            "win": np.where(outcome > 0, 1.0, np.where(outcome == 0, 0.5, 0.0)),
        }

    def means(self) -> dict[str, float]:
        return {name: float(values.mean()) for name, values in self.per_game().items()}


def panel_names(study: FleetStudy) -> list[str]:
    return list(panel_variants(study.evaluation.panel, study.evaluation.panel_seed))


def play_test_games(
    study: FleetStudy,
    red: EntityActorCritic | str,
    opponents: Sequence[str],
    games: int,
    seed: int,
    *,
    deterministic: bool = False,
) -> TestedGames:
    """``red`` (a policy, or a script's name) against ``opponents`` spread over ``games``."""
    names = spread(opponents, games)
    env = BatchedFleet(study.game, games, seed)
    rows = np.arange(games)
    player: Opponent
    if isinstance(red, str):
        player = ScriptOpponent(script_named(red, study), study.game, 0, rows)
    else:
        generator = torch.Generator().manual_seed(seed)
        player = PolicyOpponent(red, rows, generator=generator, deterministic=deterministic)
    results = play_games(env, [player], script_opponents(study, names, side=1))
    return TestedGames(names, results)


def versus(
    study: FleetStudy, net: EntityActorCritic, opponent: str, games: int, seed: int
) -> dict[str, float]:
    """The policy's Table 2 means against one script."""
    return play_test_games(study, net, [opponent], games, seed).means()
