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

from uavspec.fleet.config import FleetGame
from uavspec.fleet.scripts._view import detected_enemies
from uavspec.fleet.types import (
    ATTACK,
    FIGHTER,
    FIGHTER_ACTIONS,
    MACRO_ACTIONS,
    SHIP_ACTIONS,
    Commands,
    FleetState,
)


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


def weapon_kinds(game: FleetGame, role: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per unit of roles ``role`` (U,): (hits fighters, hits ships) bools from the role's
    air-to-air / anti-ship missiles at spawn (ships carry neither: their SAMs fire alone)."""
    fighter = role > 0
    r = np.clip(role - 1, 0, 2)
    aa = fighter & (np.asarray(game.fighter.aa_missiles)[r] > 0)
    as_ = fighter & (np.asarray(game.fighter.as_missiles)[r] > 0)
    return aa, as_


def command_masks(
    state: FleetState, side: int, game: FleetGame
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Valid commands of ``side`` as masks, True = allowed: ``type_mask`` (N, T),
    ``unit_mask`` (N, T, U_side), ``target_mask`` (N, U_side, U_side) (own unit -> enemy unit).

    ``none`` is always allowed (with any unit); fighter types need an alive fighter, ship types
    an alive ship, ``attack`` a fighter with ammunition and an alive detected enemy that its
    weapons hit. A type is allowed when some unit may carry it out.
    """
    u = game.side.units
    own = slice(side * u, (side + 1) * u)
    enemy = slice((1 - side) * u, (2 - side) * u)
    alive = state.alive[:, own]
    fighter = alive & (state.kind[own] == FIGHTER)[None, :]
    ship = alive & (state.kind[own] != FIGHTER)[None, :]
    hits_air, hits_ship = weapon_kinds(game, state.role[own])
    e_fighter = state.kind[enemy] == FIGHTER
    hittable = (hits_air[:, None] & e_fighter[None, :]) | (hits_ship[:, None] & ~e_fighter[None, :])
    seen = detected_enemies(state, side, game)
    armed = fighter & (state.ammo[:, own] > 0)
    target_mask = armed[:, :, None] & seen[:, None, :] & hittable[None, :, :]
    n, t = alive.shape[0], len(MACRO_ACTIONS)
    unit_mask = np.zeros((n, t, u), dtype=bool)
    unit_mask[:, 0] = True
    unit_mask[:, list(FIGHTER_ACTIONS)] = fighter[:, None, :]
    unit_mask[:, list(SHIP_ACTIONS)] = ship[:, None, :]
    unit_mask[:, ATTACK] = target_mask.any(axis=2)
    type_mask = unit_mask.any(axis=2)
    return type_mask, unit_mask, target_mask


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
