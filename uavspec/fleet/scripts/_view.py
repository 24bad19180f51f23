"""One side's view of N games: its own units, the enemy units it detects, missiles at it.

A side sees an enemy unit when the unit is alive and within the radar range of at least one of
the side's alive units (a fighter's ``fighter.detect_range``, a ship's ``ship.detect_range``;
the simulator's :func:`~uavspec.fleet.sim.detected`).
It also knows every active enemy missile aimed at one of its own units (a missile warning):
which unit and the time to impact; it never reads undetected enemy units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uavspec.fleet.config import FleetGame
from uavspec.fleet.sim import detected
from uavspec.fleet.types import FIGHTER, SIDES, FleetState


def _check_side(side: int) -> None:
    if side not in (0, 1):
        raise ValueError(f"side must be 0 (red) or 1 (blue), but got side={side}")


def detected_enemies(state: FleetState, side: int, game: FleetGame) -> np.ndarray:
    """(N, U_side) bool: enemy unit ``e`` (in the enemy's unit order) is alive and within the
    radar range of an alive unit of ``side`` (the simulator's :func:`~uavspec.fleet.sim.detected`)."""
    _check_side(side)
    u = game.side.units
    return np.asarray(detected(game, state)[:, side, (1 - side) * u : (2 - side) * u])


@dataclass(frozen=True)
class SideView:
    """Arrays of N games as ``side`` sees them; (N, U_side) unless noted, own units in the
    side's unit order (``order_heading`` [rad] a ship's ordered heading), enemy units (``e_*``) in the enemy's.

    ``fwd`` (scalar) is +1 for red, -1 for blue: world x times ``fwd`` is the side's own-frame
    x (its base at ``-spawn.base_distance``). ``target`` is the attacked enemy as an index of the
    enemy's units (-1 none). ``dist`` (N, U_side, U_side) [m] own unit -> enemy unit;
    ``fleet_dist`` (N, U_side) [m] enemy unit -> nearest own alive ship (inf if none).
    ``incoming_time`` [s] the soonest impact of an enemy missile aimed at each own unit (inf
    if none).
    """

    side: int
    units: int
    fwd: float
    kind: np.ndarray
    role: np.ndarray
    e_kind: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    order_heading: np.ndarray
    speed: np.ndarray
    alive: np.ndarray
    mode: np.ndarray
    target: np.ndarray
    ammo: np.ndarray
    ex: np.ndarray
    ey: np.ndarray
    e_seen: np.ndarray
    dist: np.ndarray
    fleet_dist: np.ndarray
    incoming_time: np.ndarray
    time: np.ndarray
    done: np.ndarray


def side_view(state: FleetState, side: int, game: FleetGame) -> SideView:
    """What ``side`` knows of the N games of ``state`` (undetected enemies are hidden: their
    positions are NaN)."""
    _check_side(side)
    u = game.side.units
    if state.kind.shape[0] != 2 * u:
        raise ValueError(
            f"state must hold 2 * game.side.units = {2 * u} units, but got U={state.kind.shape[0]}"
        )
    own = slice(side * u, (side + 1) * u)
    enemy = slice((1 - side) * u, (2 - side) * u)
    seen = detected_enemies(state, side, game)
    ex = np.where(seen, state.x[:, enemy], np.nan)
    ey = np.where(seen, state.y[:, enemy], np.nan)
    x, y, alive = state.x[:, own], state.y[:, own], state.alive[:, own]
    dist = np.hypot(ex[:, None, :] - x[:, :, None], ey[:, None, :] - y[:, :, None])
    dist = np.where(seen[:, None, :], dist, np.inf)
    ship = alive & (state.kind[own] != FIGHTER)[None, :]
    fleet_dist = np.where(ship[:, :, None], dist, np.inf).min(axis=1)
    target = state.target[:, own]
    target = np.where(target >= 0, target - (1 - side) * u, -1)
    aimed = (
        state.m_active[:, :, None]
        & (state.m_target[:, :, None] == np.arange(side * u, (side + 1) * u)[None, None, :])
        & (state.side[state.m_shooter] != side)[:, :, None]
    )
    incoming = np.where(aimed, state.m_time[:, :, None], np.inf).min(axis=1)
    return SideView(
        side=side,
        units=u,
        fwd=1.0 if SIDES[side] == "red" else -1.0,
        kind=state.kind[own],
        role=state.role[own],
        e_kind=state.kind[enemy],
        x=x,
        y=y,
        heading=state.heading[:, own],
        order_heading=state.order_heading[:, own],
        speed=state.speed[:, own],
        alive=alive,
        mode=state.mode[:, own],
        target=target,
        ammo=state.ammo[:, own],
        ex=ex,
        ey=ey,
        e_seen=seen,
        dist=dist,
        fleet_dist=fleet_dist,
        incoming_time=incoming,
        time=state.time,
        done=state.done,
    )
