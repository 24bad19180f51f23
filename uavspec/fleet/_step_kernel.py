"""Compiled fleet-game steps (numba): detection, command masks, commands and substeps, one game
at a time.

The arithmetic is the numpy reference's (:mod:`uavspec.fleet.sim`, :mod:`~uavspec.fleet._motion`,
:mod:`~uavspec.fleet._weapons`, :mod:`~uavspec.fleet.observe`), term by term and in its order
(no fused multiply-adds; numpy's ``mod``, ``clip``, first-index ``argmin`` and, for the score,
its order of summation), so the numbers are the reference's to the last bit. The cosines, sines
and ``hypot`` come from the C library, as numpy's do; ``arctan2`` does not: numpy's (SVML on
AVX-512 machines) rounds differently from the C library's ``atan2``, so the angles come from
numpy itself. A substep is therefore cut in two where it needs them: :func:`begin` and
:func:`advance` leave ``arctan2``'s arguments in a buffer ``(y, x)`` (N, U + M), the caller
runs ``np.arctan2`` on it, and the next :func:`advance` (or :func:`finish`) reads the angles:
columns ``[0, U)`` the heading each fighter steers by (line of sight, pursuit or orbit bearing),
columns ``U + m`` the line of sight of a missile launched into slot ``m`` (its kill probability
is set then, before it can fly: nothing reads it in between).

Per-unit constants come as four tables (:func:`unit_tables`), rows named by the ``I_*``,
``F_*`` and ``W_*`` constants; the game's numbers as one :class:`FleetParameters` vector. The
per-game pieces are compiled functions of their own, called once per game and phase: inlined
at numba's level (``inline=True``, kept for the scalar helpers) they took twice as long to
compile and ran no faster.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uavspec.fleet import _motion, _weapons
from uavspec.fleet._motion import AVOID, RETURN, patrol_centres
from uavspec.fleet._tables import AA, AS, SAM, Tables
from uavspec.fleet.config import FleetGame
from uavspec.fleet.types import (
    ATTACK,
    FIGHTER,
    MACRO_ACTIONS,
    PATROL,
    ROLES,
    SHIP_ACTIONS,
    UNIT_KINDS,
)
from uavspec.sim._jit import njit
from uavspec.sim.dynamics._parameters import KernelParameters

TWO_PI = 2 * np.pi
HALF_PI = 0.5 * np.pi
T = len(MACRO_ACTIONS)
FIRST_SHIP_ACTION = SHIP_ACTIONS[0]
LOW_SPEED, ACCELERATE, DECELERATE = (
    MACRO_ACTIONS.index(a) for a in ("low_speed", "accelerate", "decelerate")
)
TURN_LEFT, TURN_RIGHT, SPEED_UP, SPEED_DOWN = (
    MACRO_ACTIONS.index(f"ship_{a}") for a in ("turn_left", "turn_right", "speed_up", "speed_down")
)
N_KINDS, N_ROLES = len(UNIT_KINDS), len(ROLES)
INCOMING_CAP = 4.0


@dataclass(frozen=True)
class FleetParameters(KernelParameters):
    """The game's numbers as the kernels read them (:func:`fleet_parameters`)."""

    dt: float  # substep [s]
    half_width: float  # [m]
    loiter_radius: float  # [m]
    orbit_band: float  # [-]
    patrol_radius: float  # [m]
    red_patrol_x: float  # [m]
    red_patrol_y: float  # [m]
    blue_patrol_x: float  # [m]
    blue_patrol_y: float  # [m]
    time_limit: float  # [s]
    end_time: float  # time_limit - 1e-9 [s]
    loss_factor: float  # [-]
    fighter_speed_low: float  # [m/s]
    fighter_speed_step: float  # [m/s]
    fighter_speed_max: float  # [m/s]
    ship_speed_step: float  # [m/s]
    ship_speed_max: float  # [m/s]
    ship_turn: float  # one heading step [rad]
    decoy_seconds: float  # [s]
    impact_eps: float  # [s]
    max_missiles: float  # M
    score_norm: float  # (1 + loss_factor) x a side's points


_AT = FleetParameters.offsets()
# Indices into the packed vector, one per field (tests/sim/test_dynamics_parameters.py).
DT = _AT["dt"]
HALF_WIDTH = _AT["half_width"]
LOITER_RADIUS = _AT["loiter_radius"]
ORBIT_BAND = _AT["orbit_band"]
PATROL_RADIUS = _AT["patrol_radius"]
RED_PATROL_X, RED_PATROL_Y = _AT["red_patrol_x"], _AT["red_patrol_y"]
BLUE_PATROL_X, BLUE_PATROL_Y = _AT["blue_patrol_x"], _AT["blue_patrol_y"]
PATROL_CENTRES = RED_PATROL_X  # side k's centre: p[PATROL_CENTRES + 2k], then y
TIME_LIMIT = _AT["time_limit"]
END_TIME = _AT["end_time"]
LOSS_FACTOR = _AT["loss_factor"]
FIGHTER_SPEED_LOW = _AT["fighter_speed_low"]
FIGHTER_SPEED_STEP = _AT["fighter_speed_step"]
FIGHTER_SPEED_MAX = _AT["fighter_speed_max"]
SHIP_SPEED_STEP = _AT["ship_speed_step"]
SHIP_SPEED_MAX = _AT["ship_speed_max"]
F_LOW, F_STEP, F_MAX = FIGHTER_SPEED_LOW, FIGHTER_SPEED_STEP, FIGHTER_SPEED_MAX
S_STEP, S_MAX = SHIP_SPEED_STEP, SHIP_SPEED_MAX
SHIP_TURN = _AT["ship_turn"]
DECOY_SECONDS = _AT["decoy_seconds"]
IMPACT_EPS = _AT["impact_eps"]
MAX_MISSILES = _AT["max_missiles"]
SCORE_NORM = _AT["score_norm"]
N_PARAMETERS = FleetParameters.size()

I_KIND, I_ROLE, I_SIDE, I_WEAPON, I_HIT_POINTS, I_AMMO, I_DECOYS = range(7)
F_POINTS, F_SPEED_MAX, F_TURN_RATE, F_DETECT, F_INTERVAL = range(5)
W_RANGE, W_SPEED, W_P_MAX, W_P_AT_MAX_RANGE, W_HEAD_ON, W_DECOY = range(6)


def fleet_parameters(game: FleetGame, t: Tables, decoy_seconds: float) -> np.ndarray:
    """(P,) the :class:`FleetParameters` of ``game``, each as the reference computes it."""
    centre = patrol_centres(game)
    f, sh = game.fighter, game.ship
    return FleetParameters(
        dt=game.decision_interval / game.substeps,
        half_width=game.half_width,
        loiter_radius=_motion.LOITER_RADIUS,
        orbit_band=_motion.ORBIT_BAND,
        patrol_radius=game.patrol.radius,
        red_patrol_x=centre[0, 0],
        red_patrol_y=centre[0, 1],
        blue_patrol_x=centre[1, 0],
        blue_patrol_y=centre[1, 1],
        time_limit=game.time_limit,
        end_time=game.time_limit - 1e-9,
        loss_factor=game.score.loss_factor,
        fighter_speed_low=f.speed_low,
        fighter_speed_step=f.speed_step,
        fighter_speed_max=f.speed_max,
        ship_speed_step=sh.speed_step,
        ship_speed_max=sh.speed_max,
        ship_turn=float(np.deg2rad(sh.heading_step_deg)),
        decoy_seconds=decoy_seconds,
        impact_eps=_weapons.IMPACT_EPS,
        max_missiles=game.max_missiles,
        score_norm=(1.0 + game.score.loss_factor) * t.points[t.side == 0].sum(),
    ).pack()


def unit_tables(t: Tables) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``t`` as the kernels take it: (7, U) int64 rows ``I_*``, (5, U) float64 rows ``F_*``,
    (6, 3) float64 weapon rows ``W_*`` and the (2, C) carriers."""
    ints = np.stack([t.kind, t.role, t.side, t.weapon, t.hit_points, t.ammo, t.decoys])
    floats = np.stack([t.points, t.speed_max, t.turn_rate, t.detect_range, t.interval])
    weapons = np.stack(
        [t.w_range, t.w_speed, t.w_p_max, t.w_p_at_max_range, t.w_head_on, t.w_decoy]
    )
    return (
        np.ascontiguousarray(ints, np.int64),
        np.ascontiguousarray(floats, np.float64),
        np.ascontiguousarray(weapons, np.float64),
        np.ascontiguousarray(t.carriers, np.int64),
    )


# -- numpy's scalar semantics ------------------------------------------------------------------


@njit(inline=True)
def _wrap(a: float) -> float:
    """``wrap``: (a + π) mod 2π - π by numpy's float remainder (``fmod``, which is exact and
    only needed outside (-2π, 2π), then moved to the sign of 2π; an exact zero is +0)."""
    b = a + np.pi
    r = b if -TWO_PI < b < TWO_PI else np.fmod(b, TWO_PI)
    if r < 0.0:
        r += TWO_PI
    elif r == 0.0:
        r = 0.0
    return r - np.pi


@njit(inline=True)
def _maximum(a: float, b: float) -> float:
    """``np.maximum`` / the lower bound of ``np.clip`` (no nan here)."""
    return a if a > b else b


@njit(inline=True)
def _minimum(a: float, b: float) -> float:
    """``np.minimum`` / the upper bound of ``np.clip`` (no nan here)."""
    return a if a < b else b


@njit(inline=True)
def _clip(a: float, low: float, high: float) -> float:
    """``np.clip``: the minimum of the maximum."""
    return _minimum(_maximum(a, low), high)


@njit(inline=True)
def _index(i: int, u: int) -> int:
    """``np.clip(i, 0, u - 1)`` of a unit index."""
    return min(max(i, 0), u - 1)


@njit()
def _pairwise_block(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise sum of ``a[start:start + n]`` for ``n <= 128``: in order below 8,
    else 8 partial sums added as a tree, then the rest in order."""
    if n < 8:
        res = 0.0
        for i in range(start, start + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - n % 8:
        k = start + i
        r0 += a[k]
        r1 += a[k + 1]
        r2 += a[k + 2]
        r3 += a[k + 3]
        r4 += a[k + 4]
        r5 += a[k + 5]
        r6 += a[k + 6]
        r7 += a[k + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@njit()
def _pairwise(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise sum of ``a[start:start + n]``, ``n <= 256`` (a side has at most 212
    units): above 128 the two halves (the first a multiple of 8) are summed apart."""
    if n <= 128:
        return _pairwise_block(a, start, n)
    if n > 256:
        raise ValueError("pairwise sums of more than 256 terms are not implemented")
    half = n // 2
    half -= half % 8
    return _pairwise_block(a, start, half) + _pairwise_block(a, start + half, n - half)


# -- per-game pieces (game ``g``, in place) ----------------------------------------------------


@njit(inline=True)
def _distance(x: np.ndarray, y: np.ndarray, g: int, i: int, j: int) -> float:
    """[m] from unit ``i`` to unit ``j`` of game ``g`` (an entry of :func:`sim.distances`)."""
    dx = x[g, i] - x[g, j]
    dy = y[g, i] - y[g, j]
    return math.sqrt(dx * dx + dy * dy)


@njit()
def _distances(x: np.ndarray, y: np.ndarray, g: int, d: np.ndarray) -> None:
    """``d`` (U, U) [m] between every unit of game ``g`` and every enemy unit (the entries of
    :func:`sim.distances` that the game reads; between two units of a side ``d`` is left as it
    was). ``d`` is symmetric to the bit: ``x_j - x_i`` is ``-(x_i - x_j)`` exactly."""
    us = x.shape[1] // 2
    for i in range(us):
        for j in range(us, 2 * us):
            d[i, j] = d[j, i] = _distance(x, y, g, i, j)


@njit()
def _detect(
    alive: np.ndarray, ti: np.ndarray, tf: np.ndarray, g: int, d: np.ndarray, seen: np.ndarray
) -> None:
    """``seen`` (2, U): side k sees unit j (:func:`sim.detected`) from the distances ``d``: its
    own alive units always (each at 0 m of itself, radar ranges being positive), an alive
    enemy unit within the radar range of one of its alive units."""
    u = alive.shape[1]
    us = u // 2
    for k in range(2):
        for j in range(u):
            seen[k, j] = alive[g, j] and ti[I_SIDE, j] == k
    for i in range(u):
        if alive[g, i]:
            k = ti[I_SIDE, i]
            for j in range((1 - k) * us, (2 - k) * us):
                if d[i, j] <= tf[F_DETECT, i]:
                    seen[k, j] = alive[g, j]


@njit()
def _fall_back(
    alive: np.ndarray, mode: np.ndarray, target: np.ndarray, ammo: np.ndarray, g: int
) -> None:
    """An attacking fighter whose target is dead or whose ammunition is spent patrols."""
    u = mode.shape[1]
    for v in range(u):
        if mode[g, v] == ATTACK:
            aim = target[g, v]
            if aim < 0 or not alive[g, _index(aim, u)] or ammo[g, v] <= 0:
                mode[g, v] = PATROL
                target[g, v] = -1


@njit(inline=True)
def _fits(weapon: int, fighter: bool) -> bool:
    """A missile of kind ``weapon`` hits a fighter (AA) or a ship (AS); SAMs are never
    commanded."""
    return (weapon == AA and fighter) or (weapon == AS and not fighter)


@njit()
def _may_attack(
    alive: np.ndarray,
    ammo: np.ndarray,
    ti: np.ndarray,
    seen: np.ndarray,
    g: int,
    side: int,
    i: int,
    j: int,
) -> bool:
    """:func:`sim.attack_allowed` of own unit ``i`` and enemy unit ``j`` (side indices)."""
    us = alive.shape[1] // 2
    shooter, victim = side * us + i, (1 - side) * us + j
    if not (alive[g, shooter] and ammo[g, shooter] > 0 and ti[I_KIND, shooter] == FIGHTER):
        return False
    return seen[side, victim] and _fits(ti[I_WEAPON, shooter], ti[I_KIND, victim] == FIGHTER)


@njit()
def _may_carry_out(
    alive: np.ndarray,
    ammo: np.ndarray,
    ti: np.ndarray,
    seen: np.ndarray,
    g: int,
    side: int,
    typ: int,
    i: int,
) -> bool:
    """:func:`sim.unit_allowed` of command type ``typ`` and own unit ``i``."""
    us = alive.shape[1] // 2
    unit = side * us + i
    if typ == 0:
        return True
    if typ == ATTACK:
        has_target = False
        for j in range(us):
            has_target = has_target or _may_attack(alive, ammo, ti, seen, g, side, i, j)
        return has_target
    fighter = ti[I_KIND, unit] == FIGHTER
    if typ < FIRST_SHIP_ACTION:
        return alive[g, unit] and fighter
    return alive[g, unit] and not fighter


@njit()
def command_masks(
    ti: np.ndarray,
    side: int,
    g: int,
    alive: np.ndarray,
    ammo: np.ndarray,
    detected: np.ndarray,
    type_mask: np.ndarray,
    unit_mask: np.ndarray,
    target_mask: np.ndarray,
) -> None:
    """Game ``g``'s command masks of ``side`` (N, T), (N, T, U_side) and (N, U_side, U_side):
    the types, own units and enemy targets allowed (:func:`sim.unit_allowed`,
    :func:`sim.attack_allowed`, the observation's masks) by ``detected`` (N, 2, U)."""
    us = alive.shape[1] // 2
    for a in range(T):
        type_mask[g, a] = a == 0
    for i in range(us):
        shooter = side * us + i
        fighter = ti[I_KIND, shooter] == FIGHTER
        armed = alive[g, shooter] and ammo[g, shooter] > 0 and fighter
        has_target = False
        for j in range(us):
            victim = (1 - side) * us + j
            fits = _fits(ti[I_WEAPON, shooter], ti[I_KIND, victim] == FIGHTER)
            target_mask[g, i, j] = armed and detected[g, side, victim] and fits
            has_target = has_target or target_mask[g, i, j]
        for a in range(T):
            if a == 0:
                allowed = True
            elif a == ATTACK:
                allowed = has_target
            elif a < FIRST_SHIP_ACTION:
                allowed = alive[g, shooter] and fighter
            else:
                allowed = alive[g, shooter] and not fighter
            unit_mask[g, a, i] = allowed
            type_mask[g, a] = type_mask[g, a] or allowed


@njit()
def _command(
    p: np.ndarray,
    ti: np.ndarray,
    cmd: np.ndarray,
    side: int,
    seen: np.ndarray,
    g: int,
    alive: np.ndarray,
    speed: np.ndarray,
    order_heading: np.ndarray,
    decoy_time: np.ndarray,
    mode: np.ndarray,
    target: np.ndarray,
    ammo: np.ndarray,
    decoys: np.ndarray,
) -> None:
    """One side's command (:func:`sim._commands`) in running game ``g``."""
    us = alive.shape[1] // 2
    typ, i, j = cmd[g, 0], cmd[g, 1], cmd[g, 2]  # type, own unit, enemy target
    ok = 0 < typ < T and 0 <= i < us and (typ != ATTACK or 0 <= j < us)
    ok = ok and _may_carry_out(alive, ammo, ti, seen, g, side, typ, i)
    ok = ok and (typ != ATTACK or _may_attack(alive, ammo, ti, seen, g, side, i, j))
    if not ok:
        return
    u = side * us + i
    mode[g, u] = typ
    target[g, u] = (1 - side) * us + j if typ == ATTACK else -1
    v = speed[g, u]
    if typ == LOW_SPEED:
        v = p[F_LOW]
    elif typ == ACCELERATE:
        v = _minimum(v + p[F_STEP], p[F_MAX])
    elif typ == DECELERATE:
        v = _maximum(v - p[F_STEP], p[F_LOW])
    elif typ == SPEED_UP:
        v = _minimum(v + p[S_STEP], p[S_MAX])
    elif typ == SPEED_DOWN:
        v = _maximum(v - p[S_STEP], 0.0)
    speed[g, u] = v
    turn = p[SHIP_TURN] if typ == TURN_LEFT else (-p[SHIP_TURN] if typ == TURN_RIGHT else 0.0)
    order_heading[g, u] = _wrap(order_heading[g, u] + turn)
    if typ == AVOID and decoys[g, u] > 0:
        decoys[g, u] -= 1
        decoy_time[g, u] = p[DECOY_SECONDS]


@njit()
def _own_carrier(
    alive: np.ndarray, carriers: np.ndarray, x: np.ndarray, y: np.ndarray, g: int, k: int
) -> tuple[float, float]:
    """x, y [m] of side ``k``'s first alive carrier (its first if none)."""
    first = carriers[k, 0]
    for c in range(carriers.shape[1]):
        if alive[g, carriers[k, c]]:
            first = carriers[k, c]
            break
    return x[g, first], y[g, first]


@njit()
def _threat(
    ti: np.ndarray,
    seen: np.ndarray,
    d: np.ndarray,
    g: int,
    v: int,
    x: np.ndarray,
    y: np.ndarray,
    m_active: np.ndarray,
    m_x: np.ndarray,
    m_y: np.ndarray,
    m_target: np.ndarray,
) -> tuple[bool, float, float]:
    """Whether unit ``v`` has a threat, and its x, y [m] (:func:`_motion._nearest_threat`)."""
    best_m, im = np.inf, 0
    for m in range(m_x.shape[1]):
        if m_active[g, m] and m_target[g, m] == v:
            own = math.hypot(m_x[g, m] - x[g, v], m_y[g, m] - y[g, v])
            if own < best_m:
                best_m, im = own, m
    best_f, jf = np.inf, 0
    k = ti[I_SIDE, v]
    for j in range(x.shape[1]):
        enemy_fighter = ti[I_SIDE, j] != k and ti[I_KIND, j] == FIGHTER
        if enemy_fighter and seen[k, j] and d[v, j] < best_f:
            best_f, jf = d[v, j], j
    if best_m <= best_f:
        return best_m < np.inf, m_x[g, im], m_y[g, im]
    return best_f < np.inf, x[g, jf], y[g, jf]


@njit(inline=True)
def _orbit_offset(x: float, y: float, cx: float, cy: float, radius: float, band: float) -> float:
    """The orbit field's heading less its bearing (:func:`_motion.orbit_heading`)."""
    r = math.hypot(x - cx, y - cy)
    bend = _clip((r - radius) / (band * radius), -1.0, 1.0)
    return HALF_PI * (1.0 + bend)


@njit()
def _head(
    p: np.ndarray,
    ti: np.ndarray,
    tf: np.ndarray,
    carriers: np.ndarray,
    g: int,
    d: np.ndarray,
    seen: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    cooldown: np.ndarray,
    decoy_time: np.ndarray,
    alive: np.ndarray,
    mode: np.ndarray,
    target: np.ndarray,
    ammo: np.ndarray,
    m_active: np.ndarray,
    m_x: np.ndarray,
    m_y: np.ndarray,
    m_target: np.ndarray,
    ay: np.ndarray,
    ax: np.ndarray,
    offset: np.ndarray,
) -> None:
    """A substep of running game ``g`` up to its bearings: timers, fall-back, detection, the
    threats (an avoiding fighter without one patrols again), then each alive fighter's bearing
    as ``arctan2`` arguments (``ay``, ``ax`` column ``v``) and, orbiting, the orbit field's
    offset from it (:func:`_motion.desired_heading` before its angles)."""
    u = x.shape[1]
    dt = p[DT]
    for v in range(u):
        cooldown[g, v] = _maximum(cooldown[g, v] - dt, 0.0)
        decoy_time[g, v] = _maximum(decoy_time[g, v] - dt, 0.0)
    _fall_back(alive, mode, target, ammo, g)
    _distances(x, y, g, d)
    _detect(alive, ti, tf, g, d, seen)
    for v in range(u):
        if ti[I_KIND, v] != FIGHTER:
            continue
        if mode[g, v] == AVOID:
            threat, tx, ty = _threat(ti, seen, d, g, v, x, y, m_active, m_x, m_y, m_target)
            if not threat:
                mode[g, v] = PATROL
            elif alive[g, v]:
                ay[g, v], ax[g, v] = ty - y[g, v], tx - x[g, v]
        if not alive[g, v]:
            continue
        k = ti[I_SIDE, v]
        if mode[g, v] == ATTACK:
            aim = _index(target[g, v], u)
            ay[g, v], ax[g, v] = y[g, aim] - y[g, v], x[g, aim] - x[g, v]
        elif mode[g, v] == RETURN:
            cx, cy = _own_carrier(alive, carriers, x, y, g, k)
            ay[g, v], ax[g, v] = y[g, v] - cy, x[g, v] - cx
            offset[g, v] = _orbit_offset(x[g, v], y[g, v], cx, cy, p[LOITER_RADIUS], p[ORBIT_BAND])
        elif mode[g, v] == PATROL:
            cx, cy = p[PATROL_CENTRES + 2 * k], p[PATROL_CENTRES + 2 * k + 1]
            ay[g, v], ax[g, v] = y[g, v] - cy, x[g, v] - cx
            offset[g, v] = _orbit_offset(x[g, v], y[g, v], cx, cy, p[PATROL_RADIUS], p[ORBIT_BAND])


@njit(inline=True)
def _kill_probability(tw: np.ndarray, weapon: int, distance: float, aspect_angle: float) -> float:
    """:func:`_weapons.kill_probability` of one launch."""
    ratio = _minimum(distance / tw[W_RANGE, weapon], 1.0)
    pk = tw[W_P_MAX, weapon] * (1.0 - (1.0 - tw[W_P_AT_MAX_RANGE, weapon]) * (ratio * ratio))
    aspect = 1.0 - (1.0 - tw[W_HEAD_ON, weapon]) * abs(aspect_angle) / np.pi
    return _clip(pk * aspect, 0.0, 1.0)


@njit()
def _finish_launches(
    tw: np.ndarray,
    g: int,
    angle: np.ndarray,
    ay: np.ndarray,
    ax: np.ndarray,
    heading: np.ndarray,
    m_target: np.ndarray,
    m_kind: np.ndarray,
    m_p_kill: np.ndarray,
    pending: np.ndarray,
) -> None:
    """The kill probability of each missile launched in game ``g``'s last substep, from its
    line of sight (``angle`` column ``U + m``); the target's heading is still the one at
    launch (nothing has moved since)."""
    u = heading.shape[1]
    for m in range(pending.shape[1]):
        if pending[g, m]:
            dy, dx = ay[g, u + m], ax[g, u + m]
            aspect = abs(_wrap(heading[g, m_target[g, m]] - angle[g, u + m]))
            m_p_kill[g, m] = _kill_probability(tw, m_kind[g, m], math.hypot(dx, dy), aspect)
            pending[g, m] = False


@njit()
def _side_sum(a: np.ndarray, start: int, n: int, pairwise: bool) -> float:
    """``a[start:start + n].sum()`` as numpy's ``sum(axis=1)`` of an (N, n) array adds it: in
    order for N > 1, pairwise for N = 1."""
    if pairwise:
        return _pairwise(a, start, n)
    res = 0.0
    for i in range(start, start + n):
        res += a[i]
    return res


@njit()
def _score_and_end(
    p: np.ndarray,
    carriers: np.ndarray,
    g: int,
    points_lost: np.ndarray,
    pairwise: bool,
    alive: np.ndarray,
    time: np.ndarray,
    score: np.ndarray,
    done: np.ndarray,
    winner: np.ndarray,
) -> None:
    """:func:`sim._score_and_end` of running game ``g``: ``points_lost`` (U,) the points of
    the units lost this substep."""
    us = alive.shape[1] // 2
    red, blue = _side_sum(points_lost, 0, us, pairwise), _side_sum(points_lost, us, us, pairwise)
    score[g, 0] = score[g, 0] + blue - p[LOSS_FACTOR] * red
    score[g, 1] = score[g, 1] + red - p[LOSS_FACTOR] * blue
    red_out, blue_out = True, True
    for c in range(carriers.shape[1]):
        red_out = red_out and not alive[g, carriers[0, c]]
        blue_out = blue_out and not alive[g, carriers[1, c]]
    s0, s1 = score[g, 0], score[g, 1]
    by_score = 0 if s0 > s1 else (1 if s1 > s0 else 2)
    if red_out and not blue_out:
        wins = 1
    elif blue_out and not red_out:
        wins = 0
    else:
        wins = by_score
    if red_out or blue_out or time[g] >= p[END_TIME]:
        winner[g] = wins
        done[g] = True


@njit()
def _move(
    p: np.ndarray,
    ti: np.ndarray,
    tf: np.ndarray,
    g: int,
    angle: np.ndarray,
    offset: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    heading: np.ndarray,
    speed: np.ndarray,
    order_heading: np.ndarray,
    alive: np.ndarray,
    mode: np.ndarray,
) -> None:
    """Each alive unit of game ``g`` steers toward its desired heading (from its bearing
    ``angle``, :func:`_motion.desired_heading`) and flies (:func:`_motion.move`)."""
    dt, w = p[DT], p[HALF_WIDTH]
    for v in range(x.shape[1]):
        fighter = ti[I_KIND, v] == FIGHTER
        if alive[g, v]:
            h = heading[g, v] if fighter else order_heading[g, v]
            if fighter and mode[g, v] == AVOID:
                left, right = angle[g, v] + HALF_PI, angle[g, v] - HALF_PI
                near_left = abs(_wrap(left - heading[g, v])) <= abs(_wrap(right - heading[g, v]))
                h = left if near_left else right
            elif fighter and mode[g, v] == ATTACK:
                h = angle[g, v]
            elif fighter and (mode[g, v] == RETURN or mode[g, v] == PATROL):
                h = angle[g, v] + offset[g, v]
            turn = tf[F_TURN_RATE, v] * dt
            step = _clip(_wrap(h - heading[g, v]), -turn, turn)
            new = _wrap(heading[g, v] + step)
            x[g, v] = _clip(x[g, v] + speed[g, v] * math.cos(new) * dt, -w, w)
            y[g, v] = _clip(y[g, v] + speed[g, v] * math.sin(new) * dt, -w, w)
            heading[g, v] = new
        if fighter:
            order_heading[g, v] = heading[g, v]


@njit()
def _fly(
    p: np.ndarray,
    ti: np.ndarray,
    tw: np.ndarray,
    g: int,
    uniform: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    decoy_time: np.ndarray,
    alive: np.ndarray,
    hits: np.ndarray,
    mode: np.ndarray,
    m_active: np.ndarray,
    m_x: np.ndarray,
    m_y: np.ndarray,
    m_target: np.ndarray,
    m_time: np.ndarray,
    m_p_kill: np.ndarray,
    m_kind: np.ndarray,
) -> None:
    """Game ``g``'s missiles home and impact (:func:`_weapons.fly`); a unit dies at its hit
    points once every impact is rolled."""
    u, dt = x.shape[1], p[DT]
    for m in range(m_x.shape[1]):
        if not m_active[g, m]:
            continue
        aim = _index(m_target[g, m], u)
        frac = dt / _maximum(m_time[g, m], dt) if m_time[g, m] > dt else 1.0
        m_x[g, m] = m_x[g, m] + (x[g, aim] - m_x[g, m]) * frac
        m_y[g, m] = m_y[g, m] + (y[g, aim] - m_y[g, m]) * frac
        m_time[g, m] = m_time[g, m] - dt
        if m_time[g, m] <= p[IMPACT_EPS]:
            decoyed = mode[g, aim] == AVOID and decoy_time[g, aim] > 0
            pk = m_p_kill[g, m] * (tw[W_DECOY, m_kind[g, m]] if decoyed else 1.0)
            if alive[g, aim] and uniform[g, m] < pk:
                hits[g, aim] += 1
            m_active[g, m] = False
    for v in range(u):
        alive[g, v] = alive[g, v] and hits[g, v] < ti[I_HIT_POINTS, v]


@njit()
def _requests(
    ti: np.ndarray,
    tw: np.ndarray,
    g: int,
    d: np.ndarray,
    seen: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    cooldown: np.ndarray,
    alive: np.ndarray,
    mode: np.ndarray,
    target: np.ndarray,
    ammo: np.ndarray,
    fire: np.ndarray,
    aim: np.ndarray,
) -> None:
    """Who would fire now (``fire`` (U,)) and at whom (``aim``), :func:`_weapons.launch_requests`:
    an attacking fighter at its target, a ship at the nearest seen enemy fighter in its zone."""
    u = alive.shape[1]
    for v in range(u):
        k = ti[I_SIDE, v]
        fire[v] = False
        if not (alive[g, v] and cooldown[g, v] <= 0 and ammo[g, v] > 0):
            continue
        if ti[I_KIND, v] == FIGHTER:
            a = _index(target[g, v], u)
            if mode[g, v] == ATTACK and target[g, v] >= 0 and alive[g, a] and seen[k, a]:
                fire[v] = _distance(x, y, g, v, a) <= tw[W_RANGE, ti[I_WEAPON, v]]
                aim[v] = a
        else:
            best, near = np.inf, 0
            for j in range(u):
                enemy_fighter = ti[I_SIDE, j] != k and ti[I_KIND, j] == FIGHTER
                if enemy_fighter and seen[k, j] and d[v, j] <= tw[W_RANGE, SAM]:
                    fire[v] = True
                    if d[v, j] < best:
                        best, near = d[v, j], j
            aim[v] = near


@njit()
def _launch(
    ti: np.ndarray,
    tf: np.ndarray,
    tw: np.ndarray,
    g: int,
    fire: np.ndarray,
    aim: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    cooldown: np.ndarray,
    ammo: np.ndarray,
    m_active: np.ndarray,
    m_x: np.ndarray,
    m_y: np.ndarray,
    m_target: np.ndarray,
    m_shooter: np.ndarray,
    m_time: np.ndarray,
    m_kind: np.ndarray,
    ay: np.ndarray,
    ax: np.ndarray,
    pending: np.ndarray,
    fired: np.ndarray,
) -> None:
    """The requested launches into free slots, unit order first (:func:`_weapons.launch`);
    each leaves its line of sight in ``ay``, ``ax`` column ``U + slot`` and waits there
    (``pending``) for its kill probability."""
    u, m_slots = x.shape[1], m_x.shape[1]
    free = 0
    for m in range(m_slots):
        if not m_active[g, m]:
            free += 1
    rank, slot = 0, 0
    for v in range(u):
        if not fire[v]:
            continue
        if rank < free:
            while m_active[g, slot]:
                slot += 1
            victim, weapon = aim[v], ti[I_WEAPON, v]
            dx, dy = x[g, victim] - x[g, v], y[g, victim] - y[g, v]
            m_active[g, slot] = True
            m_x[g, slot], m_y[g, slot] = x[g, v], y[g, v]
            m_target[g, slot], m_shooter[g, slot] = victim, v
            m_time[g, slot] = math.hypot(dx, dy) / tw[W_SPEED, weapon]
            m_kind[g, slot] = weapon
            ammo[g, v] -= 1
            cooldown[g, v] = tf[F_INTERVAL, v]
            ay[g, u + slot], ax[g, u + slot] = dy, dx
            pending[g, slot] = True
            fired[g, v] += 1
        rank += 1


# -- the kernels -------------------------------------------------------------------------------


@njit()
def detect(
    x: np.ndarray, y: np.ndarray, alive: np.ndarray, ti: np.ndarray, tf: np.ndarray
) -> np.ndarray:
    """(N, 2, U) bool :func:`sim.detected`: side s sees unit u."""
    n, u = x.shape
    d = np.empty((u, u))
    seen = np.empty((n, 2, u), np.bool_)
    for g in range(n):
        _distances(x, y, g, d)
        _detect(alive, ti, tf, g, d, seen[g])
    return seen


@njit()
def begin(
    p: np.ndarray,
    ti: np.ndarray,
    tf: np.ndarray,
    carriers: np.ndarray,
    red: np.ndarray,
    blue: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    heading: np.ndarray,
    speed: np.ndarray,
    cooldown: np.ndarray,
    order_heading: np.ndarray,
    decoy_time: np.ndarray,
    alive: np.ndarray,
    mode: np.ndarray,
    target: np.ndarray,
    ammo: np.ndarray,
    decoys: np.ndarray,
    m_active: np.ndarray,
    m_x: np.ndarray,
    m_y: np.ndarray,
    m_target: np.ndarray,
    done: np.ndarray,
    ay: np.ndarray,
    ax: np.ndarray,
    offset: np.ndarray,
) -> None:
    """Both sides' commands ``red``, ``blue`` (N, 3) int64 in the running games (both see the
    state before either), then the first substep's :func:`_head` (in place)."""
    n, u = x.shape
    d = np.empty((u, u))
    seen = np.empty((2, u), np.bool_)
    for g in range(n):
        if done[g]:
            continue
        _distances(x, y, g, d)
        _detect(alive, ti, tf, g, d, seen)
        _command(
            p, ti, red, 0, seen, g, alive, speed, order_heading, decoy_time, mode, target, ammo,
            decoys,
        )  # fmt: skip
        _command(
            p, ti, blue, 1, seen, g, alive, speed, order_heading, decoy_time, mode, target, ammo,
            decoys,
        )  # fmt: skip
        _head(
            p, ti, tf, carriers, g, d, seen, x, y, cooldown, decoy_time, alive, mode, target,
            ammo, m_active, m_x, m_y, m_target, ay, ax, offset,
        )  # fmt: skip


@njit()
def advance(
    p: np.ndarray,
    ti: np.ndarray,
    tf: np.ndarray,
    tw: np.ndarray,
    carriers: np.ndarray,
    uniform: np.ndarray,
    angle: np.ndarray,
    last: bool,
    x: np.ndarray,
    y: np.ndarray,
    heading: np.ndarray,
    speed: np.ndarray,
    cooldown: np.ndarray,
    order_heading: np.ndarray,
    decoy_time: np.ndarray,
    alive: np.ndarray,
    hits: np.ndarray,
    mode: np.ndarray,
    target: np.ndarray,
    ammo: np.ndarray,
    m_active: np.ndarray,
    m_x: np.ndarray,
    m_y: np.ndarray,
    m_target: np.ndarray,
    m_shooter: np.ndarray,
    m_time: np.ndarray,
    m_p_kill: np.ndarray,
    m_kind: np.ndarray,
    time: np.ndarray,
    score: np.ndarray,
    done: np.ndarray,
    winner: np.ndarray,
    ay: np.ndarray,
    ax: np.ndarray,
    offset: np.ndarray,
    pending: np.ndarray,
    lost: np.ndarray,
    fired: np.ndarray,
) -> None:
    """One substep of every running game from its bearings ``angle`` = arctan2(ay, ax) (the
    rest of :func:`sim._substep` and :func:`sim._score_and_end`; ``lost`` and ``fired`` (N, U)
    accumulate the step's losses and launches), then, unless ``last`` or the game ended, the
    next substep's :func:`_head`. First, in every game, the last substep's launches get their
    kill probability. ``uniform`` (N, M) the substep's kill rolls (in place)."""
    n, u = x.shape
    d = np.empty((u, u))
    seen = np.empty((2, u), np.bool_)
    was_alive = np.empty(u, np.bool_)
    fire = np.empty(u, np.bool_)
    aim = np.empty(u, np.int64)
    points_lost = np.empty(u)
    pairwise = n == 1
    for g in range(n):
        _finish_launches(tw, g, angle, ay, ax, heading, m_target, m_kind, m_p_kill, pending)
        if done[g]:
            continue
        for v in range(u):
            was_alive[v] = alive[g, v]
        _move(p, ti, tf, g, angle, offset, x, y, heading, speed, order_heading, alive, mode)
        _fly(
            p, ti, tw, g, uniform, x, y, decoy_time, alive, hits, mode, m_active, m_x, m_y,
            m_target, m_time, m_p_kill, m_kind,
        )  # fmt: skip
        _fall_back(alive, mode, target, ammo, g)
        _distances(x, y, g, d)
        _detect(alive, ti, tf, g, d, seen)
        _requests(ti, tw, g, d, seen, x, y, cooldown, alive, mode, target, ammo, fire, aim)
        _launch(
            ti, tf, tw, g, fire, aim, x, y, cooldown, ammo, m_active, m_x, m_y, m_target,
            m_shooter, m_time, m_kind, ay, ax, pending, fired,
        )  # fmt: skip
        _fall_back(alive, mode, target, ammo, g)
        time[g] = time[g] + p[DT]
        for v in range(u):
            died = was_alive[v] and not alive[g, v]
            points_lost[v] = tf[F_POINTS, v] if died else 0.0
            lost[g, v] = lost[g, v] or died
        _score_and_end(p, carriers, g, points_lost, pairwise, alive, time, score, done, winner)
        if not last and not done[g]:
            _head(
                p, ti, tf, carriers, g, d, seen, x, y, cooldown, decoy_time, alive, mode,
                target, ammo, m_active, m_x, m_y, m_target, ay, ax, offset,
            )  # fmt: skip


@njit()
def finish(
    tw: np.ndarray,
    angle: np.ndarray,
    ay: np.ndarray,
    ax: np.ndarray,
    heading: np.ndarray,
    m_target: np.ndarray,
    m_kind: np.ndarray,
    m_p_kill: np.ndarray,
    pending: np.ndarray,
) -> None:
    """The kill probabilities of the last substep's launches (in place)."""
    for g in range(heading.shape[0]):
        _finish_launches(tw, g, angle, ay, ax, heading, m_target, m_kind, m_p_kill, pending)


@njit()
def masks(
    ti: np.ndarray, side: int, alive: np.ndarray, ammo: np.ndarray, detected: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`command_masks` of every game."""
    n, us = alive.shape[0], alive.shape[1] // 2
    type_mask = np.empty((n, T), np.bool_)
    unit_mask = np.empty((n, T, us), np.bool_)
    target_mask = np.empty((n, us, us), np.bool_)
    for g in range(n):
        command_masks(ti, side, g, alive, ammo, detected, type_mask, unit_mask, target_mask)
    return type_mask, unit_mask, target_mask
