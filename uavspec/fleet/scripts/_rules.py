"""The rule family's decisions as array functions of a :class:`~._view.SideView`.

Each function returns :class:`Wants`: per own unit (N, U_side) the command it should be given
(``type``, ``target`` among the enemy's units or -1), a ``priority`` (higher first under the
``threat`` order) and ``need`` (alive, and what it executes now is not what it should).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from uavspec.fleet.config import FleetGame
from uavspec.fleet.scripts._view import SideView
from uavspec.fleet.scripts.base import weapon_kinds
from uavspec.fleet.types import CARRIER, FIGHTER, MACRO_ACTIONS

if TYPE_CHECKING:
    from uavspec.fleet.scripts.rule_family import RuleParams, Station

LOW_SPEED, ACCELERATE, AVOID, ATTACK, RETURN, PATROL = (
    MACRO_ACTIONS.index(a)
    for a in ("low_speed", "accelerate", "avoid", "attack", "return", "patrol")
)
TURN_LEFT, TURN_RIGHT, SPEED_UP, SPEED_DOWN = (
    MACRO_ACTIONS.index(a)
    for a in ("ship_turn_left", "ship_turn_right", "ship_speed_up", "ship_speed_down")
)
KEEP_SLACK = 1.25
"""A unit attacking a target keeps it while the target is within this times the radius that
selects new targets (fewer re-taskings, so fewer of the side's one command a step)."""


@dataclass(frozen=True)
class Wants:
    """(N, U_side) each: ``type`` int, ``target`` int (-1 none), ``priority`` float, ``need``
    bool."""

    type: np.ndarray
    target: np.ndarray
    priority: np.ndarray
    need: np.ndarray


def assign(
    cand: np.ndarray, dist: np.ndarray, keep: np.ndarray, group: int, units: np.ndarray
) -> np.ndarray:
    """(N, U_side) enemy target of each of ``units`` (-1 none), at most ``group`` a target.

    ``cand`` (N, U, E) bool the targets a unit may take up, ``dist`` (N, U, E) [m], ``keep``
    (N, U) a target a unit holds on to (-1 none; counted first). The others go in unit order
    to the nearest candidate that already has attackers but fewer than ``group`` (completing a
    pair), else to the nearest candidate with none.
    """
    n, u, e = cand.shape
    rows = np.arange(n)
    out = np.full((n, u), -1, dtype=np.int64)
    counts = np.zeros((n, e), dtype=np.int64)
    for k in units:
        held = keep[:, k] >= 0
        out[held, k] = keep[held, k]
        np.add.at(counts, (rows[held], keep[held, k]), 1)
    for k in units:
        open_ = cand[:, k, :] & (counts < group)
        partial = open_ & (counts > 0)
        pool = np.where(partial.any(axis=1, keepdims=True), partial, open_)
        d = np.where(pool, dist[:, k, :], np.inf)
        best = d.argmin(axis=1)
        take = (out[:, k] < 0) & pool[rows, best]
        out[take, k] = best[take]
        np.add.at(counts, (rows[take], best[take]), 1)
    return out


def _held(view: SideView, keep_mask: np.ndarray) -> np.ndarray:
    """(N, U) the target each unit attacks now if ``keep_mask`` still allows it, else -1."""
    attacking = (view.mode == ATTACK) & (view.target >= 0)
    t = np.clip(view.target, 0, view.units - 1)
    ok = np.take_along_axis(keep_mask, t[:, :, None], axis=2)[:, :, 0]
    return np.where(attacking & ok, t, -1)


def _station(view: SideView, game: FleetGame, p: RuleParams, station: Station) -> Wants:
    """Where an idle fighter goes: ``patrol`` the patrol area, ``carrier`` (return to it) or
    ``sweep``: fly on toward the enemy (low or rising speed) while facing it within the cone
    and short of ``sweep_depth``, else patrol (which turns it round to face the enemy again)."""
    shape = view.alive.shape
    if station != "sweep":
        typ = np.full(shape, PATROL if station == "patrol" else RETURN)
        return Wants(typ, np.full(shape, -1), np.full(shape, 10.0), view.mode != typ)
    fly = LOW_SPEED if p.sweep_speed == "low" else ACCELERATE
    deep = view.x * view.fwd >= p.sweep_depth
    facing = np.cos(view.heading) * view.fwd >= np.cos(np.deg2rad(p.sweep_cone_deg))
    flying = view.mode == fly
    if p.sweep_speed == "fast":
        flying &= view.speed >= game.fighter.speed_max - game.fighter.speed_step / 2
    go = ~deep & (flying | facing)
    typ = np.where(go, fly, PATROL)
    need = np.where(go, ~flying, view.mode != PATROL)
    return Wants(typ, np.full(shape, -1), np.full(shape, 10.0), need)


def _attack_targets(
    view: SideView, game: FleetGame, p: RuleParams, armed: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(N, U) the enemy each ``armed`` fighter should attack (-1 none) and its priority:
    air-to-air fighters in groups of ``pair_size`` within ``engage_radius`` (and
    ``air_to_air_fleet_radius`` of the fleet), air-defence fighters enemy fighters within
    ``defence_radius`` of the fleet, air-to-surface fighters ships (a carrier first, or the
    nearest) while no enemy fighter is within ``strike_when_clear_radius``."""
    u = view.units
    hits_air, hits_ship = weapon_kinds(game)
    e_fighter = (view.e_kind == FIGHTER)[None, None, :]
    base = armed[:, :, None] & view.e_seen[:, None, :]
    air = base & hits_air[None, :, None] & e_fighter
    ships = base & hits_ship[None, :, None] & ~e_fighter
    d, fleet = view.dist, view.fleet_dist[:, None, :]

    def near(slack: float) -> np.ndarray:
        ok = d <= p.engage_radius * slack
        if p.air_to_air_fleet_radius is not None:
            ok &= fleet <= p.air_to_air_fleet_radius * slack
        return air & ok

    aa_units, def_units = np.flatnonzero(view.role == 1), np.flatnonzero(view.role == 2)
    target = assign(near(1.0), d, _held(view, near(KEEP_SLACK)), p.pair_size, aa_units)
    def_near = air & (fleet <= p.defence_radius)
    def_keep = _held(view, air & (fleet <= p.defence_radius * KEEP_SLACK))
    def_t = assign(def_near, d, def_keep, p.defence_pair_size, def_units)
    target[:, def_units] = def_t[:, def_units]
    prio = np.where(
        target >= 0,
        50.0
        - np.take_along_axis(d, np.clip(target, 0, u - 1)[:, :, None], axis=2)[:, :, 0]
        / p.engage_radius,
        0.0,
    )
    prio[:, def_units] += 10.0
    if p.strike_ships:
        strikers = np.flatnonzero(view.role == 3)
        fighter_d = np.where(e_fighter, d, np.inf)
        enemy_fighter_near = (fighter_d <= p.strike_when_clear_radius).any(axis=2)
        clear = ships & ~enemy_fighter_near[:, :, None]
        held = _held(view, clear)
        score = d + (
            1e7 * (view.e_kind != CARRIER)[None, None, :] if p.strike_target == "carrier" else 0.0
        )
        best = np.where(clear, score, np.inf).argmin(axis=2)
        pick = np.where(held >= 0, held, np.where(clear.any(axis=2), best, -1))
        target[:, strikers] = pick[:, strikers]
        prio[:, strikers] = np.where(pick[:, strikers] >= 0, 40.0, 0.0)
    return target, prio


def fighter_wants(view: SideView, game: FleetGame, p: RuleParams) -> Wants:
    """Each fighter's command: avoid a missile due within ``avoid_within``, else attack
    (:func:`_attack_targets`), else return when out of missiles, else its role's station."""
    fighter = view.alive & (view.kind == FIGHTER)[None, :]
    armed = fighter & (view.ammo > 0)
    target, prio = _attack_targets(view, game, p, armed)
    typ = np.where(target >= 0, ATTACK, 0)
    need = (target >= 0) & ((view.mode != ATTACK) | (view.target != target))
    empty = fighter & ~armed & p.return_when_empty
    typ = np.where(empty, RETURN, typ)
    need = np.where(empty, view.mode != RETURN, need)
    prio = np.where(empty, 20.0, prio)
    for role, station in (
        (1, p.air_to_air_station),
        (2, p.air_defence_station),
        (3, p.air_to_surface_station),
    ):
        units = view.role == role
        idle = fighter & units[None, :] & (typ == 0)
        s = _station(view, game, p, station)
        typ = np.where(idle, s.type, typ)
        need = np.where(idle, s.need, need)
        prio = np.where(idle, s.priority, prio)
    if p.avoid_on_missile:
        threat = fighter & (view.incoming_time <= p.avoid_within)
        typ = np.where(threat, AVOID, typ)
        need = np.where(threat, view.mode != AVOID, need)
        prio = np.where(threat, 100.0 + 1.0 - view.incoming_time / p.avoid_within, prio)
        target = np.where(threat, -1, target)
    target = np.where(typ == ATTACK, target, -1)
    return Wants(typ, target, prio, need & fighter)


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


def ship_wants(view: SideView, game: FleetGame, p: RuleParams) -> Wants:
    """Each ship's command: a turn toward its wanted heading while its ordered heading is more
    than half a heading step off, else a speed change toward its wanted speed. ``hold`` keeps
    the ordered heading at ``ship_speed_fraction`` of top speed, ``advance`` heads for the enemy
    base at that speed, ``retreat`` heads away from the nearest detected enemy unit (from the
    enemy base if none) at top speed."""
    ship = view.alive & (view.kind != FIGHTER)[None, :]
    shape = view.alive.shape
    speed = np.full(shape, p.ship_speed_fraction * game.ship.speed_max)
    toward_enemy = 0.0 if view.fwd > 0 else np.pi
    if p.ship_policy == "retreat":
        speed[:] = game.ship.speed_max
        nearest = view.dist.argmin(axis=2)
        seen = np.isfinite(view.dist.min(axis=2))
        ex = np.take_along_axis(np.nan_to_num(view.ex), nearest, axis=1)
        ey = np.take_along_axis(np.nan_to_num(view.ey), nearest, axis=1)
        away = np.arctan2(view.y - ey, view.x - ex)
        heading = np.where(seen, away, toward_enemy + np.pi)
    elif p.ship_policy == "advance":
        heading = np.full(shape, toward_enemy)
    else:
        heading = view.order_heading
    err = _wrap(heading - view.order_heading)
    turn = np.abs(err) > np.deg2rad(game.ship.heading_step_deg) / 2
    half = game.ship.speed_step / 2
    faster = np.where(view.speed > speed + half, SPEED_DOWN, 0)
    typ = np.where(
        turn,
        np.where(err > 0, TURN_LEFT, TURN_RIGHT),
        np.where(view.speed < speed - half, SPEED_UP, faster),
    )
    prio = 5.0 + np.abs(err) / np.pi
    return Wants(typ, np.full(shape, -1), prio, ship & (typ != 0))
