"""Who the learner plays: a frozen learned policy or a script, each on its own games of a round.

An :class:`Opponent` commands one side in a fixed set of rows (games) of a
:class:`~uavspec.fleet.env.BatchedFleet` for a whole round; rows are given at construction so
a policy's recurrent state and a script's per-game memory belong to those games only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields, replace
from typing import TYPE_CHECKING, Protocol

import numpy as np
import torch

from uavspec.algos.common.entity_nets import EntityActorCritic, fleet_batch
from uavspec.fleet.config import FleetGame
from uavspec.fleet.scripts.base import FleetScript
from uavspec.fleet.types import Commands, FleetObservation, FleetState

if TYPE_CHECKING:
    from uavspec.selfplay.spec import FleetStudy


def rows_of(obs: FleetObservation, rows: np.ndarray) -> FleetObservation:
    """The observation of the games ``rows`` only."""
    return FleetObservation(*(field[rows] for field in obs))


_SHARED = ("kind", "role", "side")


def state_rows(state: FleetState, rows: np.ndarray) -> FleetState:
    """The state of the games ``rows`` only (per-unit constants shared)."""
    changes = {f.name: getattr(state, f.name)[rows] for f in fields(state) if f.name not in _SHARED}
    return replace(state, **changes)


class Opponent(Protocol):
    """Commands of one side in the games ``rows`` (len(rows), 3)."""

    rows: np.ndarray

    def act(self, state: FleetState, obs: FleetObservation) -> Commands: ...


class PolicyOpponent:
    """A frozen :class:`EntityActorCritic` sampling its commands (seeded by ``generator``)."""

    def __init__(
        self,
        net: EntityActorCritic,
        rows: np.ndarray,
        *,
        generator: torch.Generator,
        deterministic: bool = False,
        device: torch.device | None = None,
    ) -> None:
        self.net = net
        self.rows = rows
        self.generator = generator
        self.deterministic = deterministic
        self.device = device or torch.device("cpu")
        self.hidden = net.initial_state(len(rows))

    @torch.no_grad()
    def act(self, state: FleetState, obs: FleetObservation) -> Commands:
        batch = fleet_batch(rows_of(obs, self.rows), self.device)
        actions, _, _, self.hidden = self.net.act(
            batch, self.hidden, generator=self.generator, deterministic=self.deterministic
        )
        return actions.cpu().numpy()


class ScriptOpponent:
    """A rule algorithm playing ``side`` (its commands in the games ``rows``)."""

    def __init__(self, script: FleetScript, game: FleetGame, side: int, rows: np.ndarray) -> None:
        self.script = script
        self.game = game
        self.side = side
        self.rows = rows

    def act(self, state: FleetState, obs: FleetObservation) -> Commands:
        """The script's commands for its own games (it sees only their state)."""
        return self.script.act(state_rows(state, self.rows), self.side, self.game)


def script_opponents(study: FleetStudy, names: Sequence[str], side: int) -> list[Opponent]:
    """One :class:`ScriptOpponent` per distinct name, playing ``side`` in the games it is drawn for."""
    from uavspec.selfplay.scripts import script_named

    array = np.asarray(names, dtype=object)
    return [
        ScriptOpponent(script_named(name, study), study.game, side, np.flatnonzero(array == name))
        for name in dict.fromkeys(names)
    ]
