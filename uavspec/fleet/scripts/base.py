"""The interface of a scripted (rule-based) side of the fleet game, and what makes a command valid.

A :class:`FleetScript` turns N games' :class:`~uavspec.fleet.types.FleetState` into one command
per game for one side, reading only what that side sees (:mod:`._view`). Every command it
returns is valid (:func:`valid_commands`): ``none``, or an alive unit of the kind the type
commands, and for ``attack`` an alive detected enemy unit that one of the unit's weapons can
hit, with ammunition left. :func:`command_masks` gives the same rule as masks in the layout of
:class:`~uavspec.fleet.types.FleetObservation`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Protocol

import numpy as np

from uavspec.fleet._tables import AA, AS
from uavspec.fleet.config import FleetGame
from uavspec.fleet.sim import attack_allowed, detected, tables, unit_allowed
from uavspec.fleet.types import ATTACK, FIGHTER, MACRO_ACTIONS, Commands, FleetState


class FleetScript(ABC):
    """One side's scripted commands in N games; deterministic given its construction seed.

    A script may keep per-game memory (allocated on the first :meth:`act`, for that N);
    :meth:`reset` clears it for the games that restart.
    """

    @abstractmethod
    def act(self, state: FleetState, side: int, game: FleetGame) -> Commands:
        """(N, 3) int64 commands ``type, unit, target`` of ``side`` (0 red, 1 blue); ``unit``
        indexes the side's own units, ``target`` the enemy's (both in ``[0, U_side)``)."""

    def reset(self, mask: np.ndarray) -> None:  # noqa: B027 - memoryless scripts keep nothing
        """Forget the per-game memory of the games where ``mask`` (N,) is True."""


class ScriptFactory(Protocol):
    """A registered script: ``SCRIPTS.get(name)(seed=...)`` builds one."""

    def __call__(self, *, seed: int = 0) -> FleetScript: ...


def weapon_kinds(game: FleetGame) -> tuple[np.ndarray, np.ndarray]:
    """Per unit of a side (U_side,): (hits fighters, hits ships) bools: the simulator's weapon
    of the unit (air-to-air and air-defence fighters: air-to-air missiles, air-to-surface
    fighters: anti-ship missiles; ships fire their SAMs alone, never on command)."""
    t = tables(game)
    weapon = t.weapon[: game.side.units]
    fighter = t.kind[: game.side.units] == FIGHTER
    return fighter & (weapon == AA), fighter & (weapon == AS)


def command_masks(
    state: FleetState, side: int, game: FleetGame
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Valid commands of ``side`` as masks, True = allowed: ``type_mask`` (N, T),
    ``unit_mask`` (N, T, U_side), ``target_mask`` (N, U_side, U_side) (own unit -> enemy unit).

    ``none`` is always allowed (with any unit); fighter types need an alive fighter, ship types
    an alive ship, ``attack`` a fighter with ammunition and an alive detected enemy that its
    weapon hits (the simulator's :func:`~uavspec.fleet.sim.unit_allowed` and
    :func:`~uavspec.fleet.sim.attack_allowed`). A type is allowed when some unit may carry it
    out.
    """
    seen = detected(game, state)
    unit_mask = unit_allowed(game, state, side, seen)
    target_mask = attack_allowed(game, state, side, seen)
    return unit_mask.any(axis=2), unit_mask, target_mask


def valid_commands(commands: Commands, state: FleetState, side: int, game: FleetGame) -> np.ndarray:
    """(N,) bool: each game's command is ``none`` or allowed by :func:`command_masks`."""
    cmd = np.asarray(commands)
    n, u = state.alive.shape[0], game.side.units
    if cmd.shape != (n, 3):
        raise ValueError(f"commands must have shape (N, 3) = ({n}, 3), but got {cmd.shape}")
    _, unit_mask, target_mask = command_masks(state, side, game)
    typ, unit, target = cmd[:, 0], cmd[:, 1], cmd[:, 2]
    in_range = (typ >= 0) & (typ < len(MACRO_ACTIONS)) & (unit >= 0) & (unit < u)
    rows = np.arange(n)
    t, k, e = (
        np.clip(typ, 0, len(MACRO_ACTIONS) - 1),
        np.clip(unit, 0, u - 1),
        np.clip(target, 0, u - 1),
    )
    ok = in_range & unit_mask[rows, t, k]
    ok &= (typ != ATTACK) | ((target >= 0) & (target < u) & target_mask[rows, k, e])
    return np.asarray((typ == 0) | ok)


def sanitise(commands: Commands, state: FleetState, side: int, game: FleetGame) -> Commands:
    """``commands`` (N, 3) with every invalid one (and every finished game's) made ``none``."""
    cmd = np.asarray(commands, dtype=np.int64).copy()
    bad = ~valid_commands(cmd, state, side, game) | state.done
    cmd[bad] = 0
    return cmd


def no_commands(n: int) -> Commands:
    """(n, 3) int64 zeros: ``none`` in every game."""
    return np.zeros((n, 3), dtype=np.int64)
