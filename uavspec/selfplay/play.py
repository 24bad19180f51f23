"""Play N fleet games to their end: each side commanded by opponents that cover its games.

:func:`play_games` is the one loop behind training rounds, behaviour-cloning data and panel
tests: every decision step each side's opponents command their rows, the env steps, and an
optional ``record`` callback sees red's observation, commands and reward (finished games are
frozen by the simulator; ``live`` says which games the step counted for).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.types import SIDES, FleetObservation
from uavspec.selfplay.opponents import Opponent

Record = Callable[[FleetObservation, np.ndarray, np.ndarray, np.ndarray], None]
"""``record(red_obs, red_commands, red_reward, live)`` once per decision step."""


@dataclass(frozen=True)
class GameResults:
    """The end of N games: ``winner`` (N,) 0 red, 1 blue, 2 draw; ``score`` (N, 2); ``stats``
    name -> (N, 2) per side (the env's game statistics); ``steps`` (N,) decision steps."""

    winner: np.ndarray
    score: np.ndarray
    stats: dict[str, np.ndarray]
    steps: np.ndarray

    def outcome_for(self, side: int) -> np.ndarray:
        """(N,) +1 win, 0 draw, -1 loss for ``side``."""
        return np.where(self.winner == side, 1, np.where(self.winner == 2, 0, -1))


def _covering(opponents: Sequence[Opponent], num_games: int, side: str) -> None:
    rows = np.concatenate([o.rows for o in opponents]) if opponents else np.empty(0, int)
    if np.sort(rows).tolist() != list(range(num_games)):
        raise ValueError(
            f"the {side} opponents must cover each of the {num_games} games exactly once, "
            f"but got rows {sorted(rows.tolist())}"
        )


def play_games(
    env: BatchedFleet,
    red: Sequence[Opponent],
    blue: Sequence[Opponent],
    *,
    record: Record | None = None,
) -> GameResults:
    """Reset every game of ``env``, play them all to the end, return how they ended."""
    n = env.num_envs
    _covering(red, n, SIDES[0])
    _covering(blue, n, SIDES[1])
    obs = env.reset()
    steps = np.zeros(n, dtype=np.int64)
    while not env.done.all():
        live = ~env.done
        commands = {}
        for side, opponents in zip(SIDES, (red, blue), strict=True):
            side_commands = np.zeros((n, 3), dtype=np.int64)
            for opponent in opponents:
                side_commands[opponent.rows] = opponent.act(env.state, obs[side])
            commands[side] = side_commands
        step = env.step(commands)
        if record is not None:
            record(obs[SIDES[0]], commands[SIDES[0]], step.rewards[SIDES[0]], live)
        steps += live
        obs = step.observations
    return GameResults(
        winner=env.state.winner.copy(),
        score=env.state.score.copy(),
        stats={name: value.copy() for name, value in env.stats.items()},
        steps=steps,
    )
