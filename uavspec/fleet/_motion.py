"""Fighters' macro-action behaviours and the planar kinematics of every unit.

The functions mutate the arrays of a working :class:`FleetState` copy in place; every one is
batched over N games.
"""

from __future__ import annotations

import numpy as np

from uavspec.fleet._tables import Tables, wrap
from uavspec.fleet.config import FleetGame
from uavspec.fleet.types import ATTACK, FIGHTER, MACRO_ACTIONS, PATROL, FleetState

AVOID = MACRO_ACTIONS.index("avoid")
RETURN = MACRO_ACTIONS.index("return")

LOITER_RADIUS = 5_000.0
"""[m] radius of the circle a returned fighter flies around its carrier."""
ORBIT_BAND = 0.5
"""Fraction of an orbit's radius over which the orbit field turns from tangent to radial."""


def patrol_centres(game: FleetGame) -> np.ndarray:
    """(2, 2) [m] the centre of each side's patrol octagon: ``patrol.forward`` ahead of its
    base toward the enemy (red at x < 0, blue mirrored)."""
    cx = game.spawn.base_distance - game.patrol.forward
    return np.array([[-cx, 0.0], [cx, 0.0]])


def orbit_heading(
    x: np.ndarray, y: np.ndarray, cx: np.ndarray, cy: np.ndarray, radius: float | np.ndarray
) -> np.ndarray:
    """The heading [rad] of a field that flies counter-clockwise around a circle: tangent on
    it, straight at the centre far outside, straight out at the centre (blended linearly over
    ``ORBIT_BAND · radius``). Counter-clockwise for both sides keeps the game symmetric under
    the 180° turn that maps red onto blue."""
    phi = np.arctan2(y - cy, x - cx)
    r = np.hypot(x - cx, y - cy)
    bend = np.clip((r - radius) / (ORBIT_BAND * radius), -1.0, 1.0)
    return phi + 0.5 * np.pi * (1.0 + bend)


def own_carrier(t: Tables, s: FleetState) -> tuple[np.ndarray, np.ndarray]:
    """(N, 2) x and y [m] of each side's first alive carrier (its first carrier if none)."""
    alive = s.alive[:, t.carriers]  # (N, 2, C)
    first = t.carriers[np.arange(2)[None, :], np.argmax(alive, axis=2)]  # (N, 2)
    return np.take_along_axis(s.x, first, 1), np.take_along_axis(s.y, first, 1)


def _nearest_threat(
    t: Tables, s: FleetState, seen: np.ndarray, dist: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per unit (N, U): whether a threat exists, its x and y [m]: the nearest of the missiles
    flying at it and the alive enemy fighters its side sees."""
    u = s.x.shape[1]
    units = np.arange(u)
    incoming = s.m_active[:, None, :] & (s.m_target[:, None, :] == units[None, :, None])
    tgt = np.clip(s.m_target, 0, u - 1)  # a missile's distance to the unit it flies at
    own = np.hypot(s.m_x - np.take_along_axis(s.x, tgt, 1), s.m_y - np.take_along_axis(s.y, tgt, 1))
    dm = np.where(incoming, own[:, None, :], np.inf)
    enemy_fighter = (t.side[:, None] != t.side[None, :]) & (t.kind == FIGHTER)[None, :]
    df = np.where(enemy_fighter[None] & seen[:, t.side, :], dist, np.inf)
    im, jf = np.argmin(dm, axis=2), np.argmin(df, axis=2)
    best_m = np.take_along_axis(dm, im[:, :, None], 2)[:, :, 0]
    best_f = np.take_along_axis(df, jf[:, :, None], 2)[:, :, 0]
    use_m = best_m <= best_f
    tx = np.where(use_m, np.take_along_axis(s.m_x, im, 1), np.take_along_axis(s.x, jf, 1))
    ty = np.where(use_m, np.take_along_axis(s.m_y, im, 1), np.take_along_axis(s.y, jf, 1))
    return np.isfinite(np.minimum(best_m, best_f)), tx, ty


def fall_back(t: Tables, s: FleetState) -> None:
    """An attacking fighter whose target is dead or whose ammunition is spent patrols."""
    target_alive = np.take_along_axis(s.alive, np.clip(s.target, 0, s.x.shape[1] - 1), 1)
    ended = (s.mode == ATTACK) & ((s.target < 0) | ~target_alive | (s.ammo <= 0))
    s.mode[ended] = PATROL
    s.target[ended] = -1


def desired_heading(
    game: FleetGame, t: Tables, s: FleetState, seen: np.ndarray, dist: np.ndarray
) -> np.ndarray:
    """(N, U) [rad] the heading each unit steers toward this substep.

    Ships: their ordered heading. Fighters by mode: ``attack`` pure pursuit of the target;
    ``avoid`` perpendicular to the line of sight to the nearest threat (the side nearer the
    current heading; no threat: the fighter patrols again); ``return`` an orbit of
    ``LOITER_RADIUS`` around the own carrier; ``patrol`` an orbit of the octagon's
    circumradius around the side's patrol centre; ``low_speed`` / ``accelerate`` /
    ``decelerate`` (and ``none``) straight on.
    """
    fighter = (t.kind == FIGHTER)[None, :]
    h = np.where(fighter, s.heading, s.order_heading)
    threat, tx, ty = _nearest_threat(t, s, seen, dist)
    avoiding = fighter & (s.mode == AVOID)
    s.mode[avoiding & ~threat] = PATROL
    los = np.arctan2(ty - s.y, tx - s.x)
    left, right = los + 0.5 * np.pi, los - 0.5 * np.pi
    beam = np.where(np.abs(wrap(left - s.heading)) <= np.abs(wrap(right - s.heading)), left, right)
    h = np.where(avoiding & threat, beam, h)
    target = np.clip(s.target, 0, s.x.shape[1] - 1)
    pursue = np.arctan2(
        np.take_along_axis(s.y, target, 1) - s.y, np.take_along_axis(s.x, target, 1) - s.x
    )
    h = np.where(fighter & (s.mode == ATTACK), pursue, h)
    cx, cy = own_carrier(t, s)
    home = orbit_heading(s.x, s.y, cx[:, t.side], cy[:, t.side], LOITER_RADIUS)
    h = np.where(fighter & (s.mode == RETURN), home, h)
    centre = patrol_centres(game)[t.side]  # (U, 2)
    patrol = orbit_heading(s.x, s.y, centre[:, 0], centre[:, 1], game.patrol.radius)
    return np.where(fighter & (s.mode == PATROL), patrol, h)


def move(game: FleetGame, t: Tables, s: FleetState, desired: np.ndarray, dt: float) -> None:
    """Turn toward ``desired`` at most ``turn_rate · dt``, fly ``speed · dt`` straight on,
    clamp to the map [-w, w]²; dead units stay where they are."""
    step = np.clip(wrap(desired - s.heading), -t.turn_rate * dt, t.turn_rate * dt)
    heading = wrap(s.heading + step)
    w = game.half_width
    x = np.clip(s.x + s.speed * np.cos(heading) * dt, -w, w)
    y = np.clip(s.y + s.speed * np.sin(heading) * dt, -w, w)
    alive = s.alive
    s.heading[...] = np.where(alive, heading, s.heading)
    s.x[...] = np.where(alive, x, s.x)
    s.y[...] = np.where(alive, y, s.y)
    fighter = (t.kind == FIGHTER)[None, :]
    s.order_heading[...] = np.where(fighter, s.heading, s.order_heading)
