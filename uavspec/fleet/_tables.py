"""Per-unit constants of a fleet game, derived once from its :class:`FleetGame` (cached)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache, wraps
from typing import TypeVar

import numpy as np

from uavspec.fleet.config import FleetGame, MissileModel
from uavspec.fleet.types import CARRIER, DESTROYER, FIGHTER

AA, AS, SAM = 0, 1, 2
"""Missile kinds (``m_kind``, ``weapon``): air-to-air, anti-ship, surface-to-air."""

R = TypeVar("R")


def per_game(fn: Callable[[FleetGame], R]) -> Callable[[FleetGame], R]:
    """``fn(game)`` cached: by the game object first (a game is frozen, and hashing one walks
    all its fields, which costs more than a simulator call at small N), then by its value."""
    by_value = lru_cache(maxsize=32)(fn)
    recent: dict[int, tuple[FleetGame, R]] = {}

    @wraps(fn)
    def cached(game: FleetGame) -> R:
        hit = recent.get(id(game))
        if hit is not None and hit[0] is game:
            return hit[1]
        value = by_value(game)
        if len(recent) >= 64:
            recent.clear()
        recent[id(game)] = (game, value)  # holding the game keeps its id from being reused
        return value

    return cached


@dataclass(frozen=True)
class Tables:
    """Arrays (U,) over a game's units (side 0's then side 1's), the same in every game.

    ``weapon`` the missile kind a unit fires (fighters of role air_to_air / air_defence: AA,
    air_to_surface: AS; ships: SAM); ``ammo`` and ``decoys`` its stores at the start;
    ``hit_points`` hits that destroy it (a fighter: 1); ``points`` its score value;
    ``speed_max`` [m/s], ``turn_rate`` [rad/s], ``detect_range`` [m], ``interval`` [s] between
    two shots. Weapon arrays (3,) by missile kind: ``w_range`` [m], ``w_speed`` [m/s],
    ``w_p_max``, ``w_p_at_max_range``, ``w_head_on``, ``w_decoy``. ``carriers`` (2, C) the
    game-wide indices of each side's carriers.
    """

    u_side: int
    kind: np.ndarray
    role: np.ndarray
    side: np.ndarray
    weapon: np.ndarray
    ammo: np.ndarray
    decoys: np.ndarray
    hit_points: np.ndarray
    points: np.ndarray
    speed_max: np.ndarray
    turn_rate: np.ndarray
    detect_range: np.ndarray
    interval: np.ndarray
    w_range: np.ndarray
    w_speed: np.ndarray
    w_p_max: np.ndarray
    w_p_at_max_range: np.ndarray
    w_head_on: np.ndarray
    w_decoy: np.ndarray
    carriers: np.ndarray


def _one_side(game: FleetGame) -> tuple[np.ndarray, np.ndarray]:
    forces = game.side
    f = forces.fighters
    kind = [CARRIER] * forces.carriers + [DESTROYER] * forces.destroyers
    kind += [FIGHTER] * f.count
    role = [0] * (forces.carriers + forces.destroyers)
    role += [1] * f.air_to_air + [2] * f.air_defence + [3] * f.air_to_surface
    return np.array(kind, np.int64), np.array(role, np.int64)


@per_game
def tables(game: FleetGame) -> Tables:
    """The per-unit constants of ``game`` (cached: a game is frozen)."""
    kind1, role1 = _one_side(game)
    u_side = kind1.size
    kind, role = np.tile(kind1, 2), np.tile(role1, 2)
    side = np.repeat(np.arange(2, dtype=np.int64), u_side)
    fighter = kind == FIGHTER
    r = np.clip(role - 1, 0, 2)
    weapon = np.where(fighter, np.where(role == 3, AS, AA), SAM)
    aa, as_ = np.array(game.fighter.aa_missiles), np.array(game.fighter.as_missiles)
    sam = np.array(game.ship.sam_missiles)
    ammo = np.where(fighter, np.where(weapon == AA, aa[r], as_[r]), sam[np.minimum(kind, 1)])
    ship_hp = np.where(kind == CARRIER, game.ship.carrier_hits, game.ship.destroyer_hits)
    sc = game.score
    points = np.select([kind == CARRIER, kind == DESTROYER], [sc.carrier, sc.destroyer], sc.fighter)
    models: list[MissileModel] = [
        game.weapons.air_to_air,
        game.weapons.anti_ship,
        game.weapons.surface_to_air,
    ]

    def per_weapon(name: str) -> np.ndarray:
        return np.array([getattr(m, name) for m in models], np.float64)

    return Tables(
        u_side=u_side,
        kind=kind,
        role=role,
        side=side,
        weapon=weapon.astype(np.int64),
        ammo=ammo.astype(np.int64),
        decoys=np.where(fighter, game.fighter.decoys, 0).astype(np.int64),
        hit_points=np.where(fighter, 1, ship_hp).astype(np.int64),
        points=points.astype(np.float64),
        speed_max=np.where(fighter, game.fighter.speed_max, game.ship.speed_max),
        turn_rate=np.deg2rad(
            np.where(fighter, game.fighter.turn_rate_deg, game.ship.turn_rate_deg)
        ),
        detect_range=np.where(fighter, game.fighter.detect_range, game.ship.detect_range),
        interval=np.where(fighter, game.fighter.fire_interval, game.ship.sam_interval),
        w_range=per_weapon("range"),
        w_speed=per_weapon("speed"),
        w_p_max=per_weapon("p_max"),
        w_p_at_max_range=per_weapon("p_at_max_range"),
        w_head_on=per_weapon("head_on_factor"),
        w_decoy=per_weapon("decoy_factor"),
        carriers=np.stack([np.flatnonzero((kind == CARRIER) & (side == s)) for s in (0, 1)]),
    )


def wrap(angle: np.ndarray) -> np.ndarray:
    """Angles wrapped to [-π, π)."""
    return (angle + np.pi) % (2 * np.pi) - np.pi
