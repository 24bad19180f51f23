"""The fleet game's batched simulator: pure functions over :class:`FleetState` (N games).

>>> streams = [np.random.default_rng(k) for k in range(4)]       # one stream per game
>>> state = initial(game, 4, streams)
>>> state, events = transition(game, state, red_commands, blue_commands, streams)

Randomness comes only from the ``rng`` argument: one Generator for the whole batch, or a
sequence of N Generators, one per game. Every call draws a fixed-shape block per game (spawn
uniforms and normals; ``substeps × max_missiles`` kill uniforms per decision step), so the
stream never depends on what happened, and with per-game streams game i of a batch equals the
same game run alone.

Commands (see :mod:`uavspec.fleet.types`) that cannot be carried out are ignored, never
raised: a type or unit index out of range, a dead unit, a fighter type for a ship or a ship
type for a fighter, an ``attack`` whose target index is out of range, dead, not seen by the
side or of the wrong kind for the fighter's weapon, or by a fighter without ammunition (see
:func:`attack_allowed`, which the observation's masks use too). Only commands that are not
an (N, 3) integer array raise (a ``ValueError``: a caller's bug, not a player's move). Games that
are done are returned unchanged.

:func:`transition`, :func:`detected`, :func:`unit_allowed` and :func:`attack_allowed` run
compiled kernels (:mod:`._step_kernel`) unless the simulator backend is ``"numpy"``
(:mod:`uavspec.sim._jit`); the numpy functions here are the reference, which the kernels follow
to the last bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields, replace
from typing import NamedTuple

import numpy as np

from uavspec.fleet import _motion, _step_kernel, _weapons
from uavspec.fleet._motion import LOITER_RADIUS, patrol_centres
from uavspec.fleet._tables import AA, AS, Tables, per_game, tables, wrap
from uavspec.fleet.config import FleetGame
from uavspec.fleet.types import (
    ATTACK,
    FIGHTER,
    FIGHTER_ACTIONS,
    MACRO_ACTIONS,
    PATROL,
    SHIP_ACTIONS,
    Commands,
    FleetState,
)
from uavspec.sim import _jit

__all__ = [
    "DECOY_SECONDS",
    "LOITER_RADIUS",
    "Rng",
    "StepEvents",
    "attack_allowed",
    "command",
    "detected",
    "distances",
    "initial",
    "patrol_centres",
    "select",
    "tables",
    "transition",
    "unit_allowed",
]

Rng = np.random.Generator | Sequence[np.random.Generator]
"""One Generator for the batch, or one per game (game i draws only from ``rng[i]``)."""

DECOY_SECONDS = 10.0
"""[s] a decoy dropped by ``avoid`` stays active."""

_A = {name: code for code, name in enumerate(MACRO_ACTIONS)}
_SHARED = ("kind", "role", "side")


class StepEvents(NamedTuple):
    """Counts of one decision step, (N, 2) int64 per game and side: ``fighters_lost`` and
    ``ships_lost`` (own units destroyed), ``fighters_destroyed`` and ``ships_destroyed``
    (enemy units destroyed), ``missiles_fired``."""

    fighters_lost: np.ndarray
    ships_lost: np.ndarray
    fighters_destroyed: np.ndarray
    ships_destroyed: np.ndarray
    missiles_fired: np.ndarray


def _draw(rng: Rng, n: int, shape: tuple[int, ...], normal: bool = False) -> np.ndarray:
    """(n, *shape) uniforms in [0, 1) (or standard normals): one block from ``rng`` or one
    block per game from ``rng[i]``."""
    if isinstance(rng, np.random.Generator):
        return rng.standard_normal((n, *shape)) if normal else rng.random((n, *shape))
    if len(rng) != n:
        raise ValueError(f"rng must hold one Generator per game ({n}), but got len(rng)={len(rng)}")
    out = np.empty((n, *shape))
    for g, row in zip(rng, out, strict=True):  # each fills its row as it would a new array
        if normal:
            g.standard_normal(out=row)
        else:
            g.random(out=row)
    return out


def initial(game: FleetGame, n: int, rng: Rng) -> FleetState:
    """N new games: each side's units spawned around its base per ``game.spawn``, mirror
    images in distribution (blue's draws turned by 180°); ships at half speed, fighters at
    ``speed_low`` in mode ``patrol``; stores from ``game.fighter`` / ``game.ship``."""
    t = tables(game)
    us, u, sp = t.u_side, 2 * t.u_side, game.spawn
    box = _draw(rng, n, (2, us, 2)) * 2.0 - 1.0  # (N, side, unit, xy) in [-1, 1)
    turn = _draw(rng, n, (2, us), normal=True).reshape(n, u)
    box = box.reshape(n, u, 2)
    fighter = t.kind == FIGHTER
    half = np.where(fighter[:, None], sp.fighter_spread, sp.ship_spread)  # (U, 2)
    lx = -sp.base_distance + np.where(fighter, sp.fighter_forward, 0.0) + box[..., 0] * half[:, 0]
    ly = box[..., 1] * half[:, 1]
    mirror = np.where(t.side == 1, -1.0, 1.0)
    heading = wrap(np.deg2rad(sp.heading_std_deg) * turn + np.where(t.side == 1, np.pi, 0.0))
    w = game.half_width
    speed = np.where(fighter, game.fighter.speed_low, 0.5 * game.ship.speed_max)
    m = game.max_missiles

    def full(value: float | np.ndarray, dtype: type) -> np.ndarray:
        return np.broadcast_to(np.asarray(value, dtype), (n, u)).copy()

    return FleetState(
        kind=t.kind.copy(),
        role=t.role.copy(),
        side=t.side.copy(),
        x=np.clip(lx * mirror, -w, w),
        y=np.clip(ly * mirror, -w, w),
        heading=heading,
        speed=full(speed, np.float64),
        alive=full(True, np.bool_),
        hits=full(0, np.int64),
        mode=full(np.where(fighter, PATROL, 0), np.int64),
        target=full(-1, np.int64),
        ammo=full(t.ammo, np.int64),
        decoys=full(t.decoys, np.int64),
        cooldown=full(0.0, np.float64),
        order_heading=heading.copy(),
        decoy_time=full(0.0, np.float64),
        m_active=np.zeros((n, m), np.bool_),
        m_x=np.zeros((n, m)),
        m_y=np.zeros((n, m)),
        m_target=np.full((n, m), -1, np.int64),
        m_shooter=np.full((n, m), -1, np.int64),
        m_time=np.zeros((n, m)),
        m_p_kill=np.zeros((n, m)),
        m_kind=np.zeros((n, m), np.int64),
        time=np.zeros(n),
        score=np.zeros((n, 2)),
        done=np.zeros(n, np.bool_),
        winner=np.full(n, -1, np.int64),
    )


def _copy(s: FleetState) -> FleetState:
    return replace(
        s, **{f.name: getattr(s, f.name).copy() for f in fields(s) if f.name not in _SHARED}
    )


def select(mask: np.ndarray, new: FleetState, old: FleetState) -> FleetState:
    """Games ``mask`` (N,) bool taken from ``new``, the others from ``old`` (new arrays)."""
    out = {}
    for f in fields(old):
        a, b = getattr(new, f.name), getattr(old, f.name)
        if f.name in _SHARED:
            out[f.name] = b
        else:
            out[f.name] = np.where(mask.reshape(-1, *([1] * (b.ndim - 1))), a, b)
    return FleetState(**out)


def distances(s: FleetState) -> np.ndarray:
    """(N, U, U) [m] between every two units."""
    dx = s.x[:, :, None] - s.x[:, None, :]
    dy = s.y[:, :, None] - s.y[:, None, :]
    return np.sqrt(dx * dx + dy * dy)


class KernelTables(NamedTuple):
    """A game's constants as the kernels take them (:mod:`._step_kernel`)."""

    params: np.ndarray
    ints: np.ndarray
    floats: np.ndarray
    weapons: np.ndarray
    carriers: np.ndarray


@per_game
def kernel_tables(game: FleetGame) -> KernelTables:
    """The kernels' constants of ``game`` (cached)."""
    t = tables(game)
    params = _step_kernel.fleet_parameters(game, t, DECOY_SECONDS)
    return KernelTables(params, *_step_kernel.unit_tables(t))


def detected(game: FleetGame, state: FleetState, dist: np.ndarray | None = None) -> np.ndarray:
    """(N, 2, U) bool: side s sees unit u, an alive unit within the detect range (fighter or
    ship radar) of one of side s's alive units (so its own alive units always)."""
    if dist is None and _jit.backend() == "numba":
        k = kernel_tables(game)
        return _step_kernel.detect(state.x, state.y, state.alive, k.ints, k.floats)
    t = tables(game)
    d = distances(state) if dist is None else dist
    covers = state.alive[:, :, None] & (d <= t.detect_range[None, :, None])  # observer, observed
    seen = np.stack([covers[:, t.side == k, :].any(axis=1) for k in (0, 1)], axis=1)
    return seen & state.alive[:, None, :]


def unit_allowed(game: FleetGame, state: FleetState, side: int, seen: np.ndarray) -> np.ndarray:
    """(N, T, U_side) bool: the own units that may carry out each command type: ``none`` any
    unit (the unit is ignored); fighter types an alive fighter; ``attack`` one with a target
    (:func:`attack_allowed`); ship types an alive ship."""
    if _jit.backend() == "numba":
        return _compiled_masks(game, state, side, seen)[1]
    t = tables(game)
    own = slice(side * t.u_side, (side + 1) * t.u_side)
    alive = state.alive[:, own]
    fighter = alive & (t.kind[own] == FIGHTER)[None, :]
    ship = alive & ~(t.kind[own] == FIGHTER)[None, :]
    out = np.zeros((alive.shape[0], len(MACRO_ACTIONS), t.u_side), np.bool_)
    out[:, 0] = True
    out[:, list(FIGHTER_ACTIONS)] = fighter[:, None, :]
    out[:, list(SHIP_ACTIONS)] = ship[:, None, :]
    out[:, ATTACK] = attack_allowed(game, state, side, seen).any(axis=2)
    return out


def attack_allowed(game: FleetGame, state: FleetState, side: int, seen: np.ndarray) -> np.ndarray:
    """(N, U_side, U_side) bool: own unit i may attack enemy unit j: i an alive fighter with
    ammunition, j alive and seen by the side, a fighter for an AA weapon (air_to_air,
    air_defence) and a ship for an anti-ship weapon (air_to_surface)."""
    if _jit.backend() == "numba":
        return _compiled_masks(game, state, side, seen)[2]
    t = tables(game)
    us = t.u_side
    own = slice(side * us, (side + 1) * us)
    enemy = slice((1 - side) * us, (2 - side) * us)
    shooter = state.alive[:, own] & (state.ammo[:, own] > 0) & (t.kind[own] == FIGHTER)[None, :]
    target = seen[:, side, enemy]  # alive and seen
    e_fighter = t.kind[enemy] == FIGHTER
    fits = np.where((t.weapon[own] == AA)[:, None], e_fighter[None, :], False)
    fits |= np.where((t.weapon[own] == AS)[:, None], ~e_fighter[None, :], False)
    return shooter[:, :, None] & target[:, None, :] & fits[None]


def _compiled_masks(
    game: FleetGame, state: FleetState, side: int, seen: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The type, unit and target masks of ``side`` by :func:`_step_kernel.masks`."""
    k = kernel_tables(game)
    seen = np.ascontiguousarray(seen, np.bool_)
    return _step_kernel.masks(k.ints, side, state.alive, state.ammo, seen)


def command(game: FleetGame, state: FleetState, red: Commands, blue: Commands) -> FleetState:
    """``state`` (new arrays) with both sides' valid commands (N, 3) applied to the running
    games, nothing integrated: a unit takes the commanded mode (and target); ``low_speed`` /
    ``accelerate`` / ``decelerate`` and ``ship_speed_*`` change its speed at once (fighters
    within [speed_low, speed_max], ships [0, speed_max]); ``ship_turn_*`` turn its ordered
    heading by one step (left: counter-clockwise); ``avoid`` drops a decoy if one is left.
    Both sides see the state before either command."""
    s = _copy(state)
    seen = detected(game, s)
    _commands(game, s, red, 0, seen)
    _commands(game, s, blue, 1, seen)
    return s


def _checked(cmd: Commands, n: int) -> np.ndarray:
    """``cmd`` as an array; a ``ValueError`` unless it is (N, 3)."""
    cmd = np.asarray(cmd)
    if cmd.shape != (n, 3):
        raise ValueError(f"commands must have shape (N, 3) = ({n}, 3), but got {cmd.shape}")
    return cmd


def _commands(game: FleetGame, s: FleetState, cmd: Commands, side: int, seen: np.ndarray) -> None:
    """Apply one side's valid commands to the running games of ``s`` (in place)."""
    t = tables(game)
    n, us = s.done.shape[0], t.u_side
    cmd = _checked(cmd, n)
    typ, unit, tgt = (
        cmd[:, 0].astype(np.int64),
        cmd[:, 1].astype(np.int64),
        cmd[:, 2].astype(np.int64),
    )
    ok = ~s.done & (typ > 0) & (typ < len(MACRO_ACTIONS)) & (unit >= 0) & (unit < us)
    ok &= (typ != ATTACK) | ((tgt >= 0) & (tgt < us))
    rows = np.arange(n)
    i, j = np.clip(unit, 0, us - 1), np.clip(tgt, 0, us - 1)
    unit_ok = unit_allowed(game, s, side, seen)[rows, np.clip(typ, 0, len(MACRO_ACTIONS) - 1), i]
    attack_ok = attack_allowed(game, s, side, seen)[rows, i, j]
    ok &= unit_ok & ((typ != ATTACK) | attack_ok)
    g, code = rows[ok], typ[ok]
    u = side * us + i[ok]
    s.mode[g, u] = code
    s.target[g, u] = np.where(code == ATTACK, (1 - side) * us + j[ok], -1)
    f, sh = game.fighter, game.ship
    speed = s.speed[g, u]
    speed = np.where(code == _A["low_speed"], f.speed_low, speed)
    speed = np.where(code == _A["accelerate"], np.minimum(speed + f.speed_step, f.speed_max), speed)
    speed = np.where(code == _A["decelerate"], np.maximum(speed - f.speed_step, f.speed_low), speed)
    speed = np.where(
        code == _A["ship_speed_up"], np.minimum(speed + sh.speed_step, sh.speed_max), speed
    )
    speed = np.where(code == _A["ship_speed_down"], np.maximum(speed - sh.speed_step, 0.0), speed)
    s.speed[g, u] = speed
    turn = np.deg2rad(sh.heading_step_deg)
    turn = np.select(
        [code == _A["ship_turn_left"], code == _A["ship_turn_right"]], [turn, -turn], 0.0
    )
    s.order_heading[g, u] = wrap(s.order_heading[g, u] + turn)
    drop = (code == _A["avoid"]) & (s.decoys[g, u] > 0)
    s.decoys[g[drop], u[drop]] -= 1
    s.decoy_time[g[drop], u[drop]] = DECOY_SECONDS


def _substep(
    game: FleetGame, t: Tables, s: FleetState, dt: float, uniform: np.ndarray
) -> np.ndarray:
    """One integration step of ``dt`` [s] of every game of ``s`` (in place): timers, the
    fighters' behaviours, motion, missile flight and impacts, launches, time. Returns the
    (N, U) launched."""
    s.cooldown[...] = np.maximum(s.cooldown - dt, 0.0)
    s.decoy_time[...] = np.maximum(s.decoy_time - dt, 0.0)
    _motion.fall_back(t, s)
    dist = distances(s)
    desired = _motion.desired_heading(game, t, s, detected(game, s, dist), dist)
    _motion.move(game, t, s, desired, dt)
    _weapons.fly(t, s, dt, uniform)
    _motion.fall_back(t, s)
    dist = distances(s)
    fire, target = _weapons.launch_requests(t, s, detected(game, s, dist), dist)
    fired = _weapons.launch(t, s, fire, target)
    _motion.fall_back(t, s)
    s.time[...] = s.time + dt
    return fired


def _score_and_end(game: FleetGame, t: Tables, s: FleetState, lost: np.ndarray) -> None:
    """Add the points of the units ``lost`` (N, U) this substep to the scores, then end the
    games whose side lost its last carrier (the other side wins; both: the score decides)
    or that reached the time limit (the higher score wins, equal scores draw: winner 2)."""
    points = lost * t.points[None, :]
    by_side = np.stack([points[:, t.side == k].sum(axis=1) for k in (0, 1)], axis=1)  # (N, 2)
    s.score[...] = s.score + by_side[:, ::-1] - game.score.loss_factor * by_side
    carriers = s.alive[:, t.carriers].any(axis=2)  # (N, 2)
    red_out, blue_out = ~carriers[:, 0], ~carriers[:, 1]
    time_up = s.time >= game.time_limit - 1e-9
    by_score = np.where(
        s.score[:, 0] > s.score[:, 1], 0, np.where(s.score[:, 1] > s.score[:, 0], 1, 2)
    )
    winner = np.where(red_out & ~blue_out, 1, np.where(blue_out & ~red_out, 0, by_score))
    end = ~s.done & (red_out | blue_out | time_up)
    s.winner[...] = np.where(end, winner, s.winner)
    s.done[...] = s.done | end


def transition(
    game: FleetGame, state: FleetState, red: Commands, blue: Commands, rng: Rng
) -> tuple[FleetState, StepEvents]:
    """One decision step of N games: both sides' commands (N, 3), then ``game.substeps``
    integration steps of ``decision_interval / substeps`` seconds. A game that ends in a
    substep is frozen from then on; games done before the call come back unchanged (zero
    events). Returns the new state (new arrays; ``state`` is not modified) and the step's
    :class:`StepEvents`."""
    t = tables(game)
    n = state.done.shape[0]
    uniforms = _draw(rng, n, (game.substeps, game.max_missiles))
    if _jit.backend() == "numba":
        return _compiled_transition(game, t, state, red, blue, uniforms)
    s = command(game, state, red, blue)
    dt = game.decision_interval / game.substeps
    lost = np.zeros((n, 2 * t.u_side), np.bool_)
    fired = np.zeros((n, 2 * t.u_side), np.int64)
    for k in range(game.substeps):
        running = ~s.done
        new = _copy(s)
        shots = _substep(game, t, new, dt, uniforms[:, k])
        died = s.alive & ~new.alive
        _score_and_end(game, t, new, died)
        s = select(running, new, s)
        lost |= died & running[:, None]
        fired += shots & running[:, None]
    return s, _events(t, lost, fired)


def _compiled_transition(
    game: FleetGame,
    t: Tables,
    state: FleetState,
    red: Commands,
    blue: Commands,
    uniforms: np.ndarray,
) -> tuple[FleetState, StepEvents]:
    """:func:`transition` by the kernels: the commands and the first substep's start
    (:func:`_step_kernel.begin`), then per substep numpy's ``arctan2`` of the bearings the
    kernels left and the substep's rest (:func:`_step_kernel.advance`)."""
    n, u = state.x.shape
    m = game.max_missiles
    red_cmd = _checked(red, n).astype(np.int64)
    blue_cmd = _checked(blue, n).astype(np.int64)
    k = kernel_tables(game)
    s = _copy(state)
    ay, ax = np.zeros((n, u + m)), np.zeros((n, u + m))  # arctan2(ay, ax): bearings, launches
    offset = np.zeros((n, u))
    pending = np.zeros((n, m), np.bool_)
    lost, fired = np.zeros((n, u), np.bool_), np.zeros((n, u), np.int64)
    _step_kernel.begin(
        k.params, k.ints, k.floats, k.carriers, red_cmd, blue_cmd, s.x, s.y, s.heading, s.speed,
        s.cooldown, s.order_heading, s.decoy_time, s.alive, s.mode, s.target, s.ammo, s.decoys,
        s.m_active, s.m_x, s.m_y, s.m_target, s.done, ay, ax, offset,
    )  # fmt: skip
    for j in range(game.substeps):
        _step_kernel.advance(
            k.params, k.ints, k.floats, k.weapons, k.carriers,
            np.ascontiguousarray(uniforms[:, j]), np.arctan2(ay, ax), j == game.substeps - 1,
            s.x, s.y, s.heading, s.speed, s.cooldown, s.order_heading, s.decoy_time, s.alive,
            s.hits, s.mode, s.target, s.ammo, s.m_active, s.m_x, s.m_y, s.m_target, s.m_shooter,
            s.m_time, s.m_p_kill, s.m_kind, s.time, s.score, s.done, s.winner, ay, ax, offset,
            pending, lost, fired,
        )  # fmt: skip
    _step_kernel.finish(
        k.weapons, np.arctan2(ay, ax), ay, ax, s.heading, s.m_target, s.m_kind, s.m_p_kill, pending
    )
    return s, _events(t, lost, fired)


def _events(t: Tables, lost: np.ndarray, fired: np.ndarray) -> StepEvents:
    fighter = t.kind == FIGHTER

    def per_side(a: np.ndarray) -> np.ndarray:  # side 0's units, then side 1's
        return a.reshape(a.shape[0], 2, t.u_side).sum(axis=2, dtype=np.int64)

    fighters_lost, ships_lost = per_side(lost & fighter), per_side(lost & ~fighter)
    return StepEvents(
        fighters_lost=fighters_lost,
        ships_lost=ships_lost,
        fighters_destroyed=fighters_lost[:, ::-1].copy(),
        ships_destroyed=ships_lost[:, ::-1].copy(),
        missiles_fired=per_side(fired),
    )
