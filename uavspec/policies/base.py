"""The one interface every action source of a game satisfies.

An agent's actions enter a game through one place (:meth:`uavspec.envs.game.BatchedGame.step`,
a dict ``agent -> (N, A)`` in [-1, 1]); a :class:`Policy` produces them for one agent in N
games from its observations (N, D) and, for sources that need more than the observation (the
scripts), a :class:`GameView` of the games now.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from uavspec.sim.types import BodyState


@dataclass(frozen=True)
class GameView:
    """What a policy may read of N games besides its observation, at the current step.

    ``agent``: the agent acted for; ``bodies``: every agent's body (name -> (N,) arrays);
    ``target``: (N, 3) [m]; ``action_names``: the agent's action channels, in order (what
    each column of the returned actions commands); ``alive``: name -> (N,) bool.
    """

    agent: str
    bodies: Mapping[str, BodyState]
    target: np.ndarray
    action_names: tuple[str, ...]
    alive: Mapping[str, np.ndarray]


@runtime_checkable
class Policy(Protocol):
    """Actions (N, A) in [-1, 1] for one agent's observations (N, D) in N games."""

    def act(
        self, obs: np.ndarray, *, deterministic: bool = True, view: GameView | None = None
    ) -> np.ndarray: ...


__all__ = ["GameView", "Policy"]
