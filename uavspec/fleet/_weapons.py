"""Missiles of the fleet game: kill probability, launches into slots, homing flight, impacts.

The functions mutate the arrays of a working :class:`FleetState` copy in place (the simulator
owns that copy); every one is batched over N games.
"""

from __future__ import annotations

import numpy as np

from uavspec.fleet._tables import SAM, Tables, wrap
from uavspec.fleet.types import ATTACK, FIGHTER, MACRO_ACTIONS, FleetState

AVOID = MACRO_ACTIONS.index("avoid")
IMPACT_EPS = 1e-9  # [s]: a missile whose time to impact is below this hits


def kill_probability(
    t: Tables, weapon: np.ndarray, distance: np.ndarray, aspect_angle: np.ndarray
) -> np.ndarray:
    """``p_max · (1 - (1 - p_at_max_range) · (d / range)²) · aspect`` of each launch.

    ``weapon`` missile kinds, ``distance`` [m] at launch, ``aspect_angle`` [rad] in [0, π]
    between the target's heading and the line of sight (0: a shot at its tail, π: head-on);
    ``aspect = 1 - (1 - head_on_factor) · angle / π``. Same shapes in, same shape out.
    """
    ratio = np.minimum(distance / t.w_range[weapon], 1.0)
    p = t.w_p_max[weapon] * (1.0 - (1.0 - t.w_p_at_max_range[weapon]) * ratio**2)
    aspect = 1.0 - (1.0 - t.w_head_on[weapon]) * np.abs(aspect_angle) / np.pi
    return np.clip(p * aspect, 0.0, 1.0)


def _gather(a: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``a[n, index[n, k]]`` (index clipped to a valid unit)."""
    return np.take_along_axis(a, np.clip(index, 0, a.shape[1] - 1), axis=1)


def launch_requests(
    t: Tables, s: FleetState, seen: np.ndarray, dist: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Who would fire now and at whom: (N, U) bool and (N, U) target unit index.

    A fighter attacking fires at its target when the target is alive, seen by the fighter's
    side and within the weapon's range; a ship fires its SAM at the nearest seen enemy fighter
    within SAM range. Both need ``cooldown <= 0`` and ammunition. ``seen`` (N, 2, U),
    ``dist`` (N, U, U) [m] between units.
    """
    u = s.x.shape[1]
    ready = s.alive & (s.cooldown <= 0) & (s.ammo > 0)
    target = np.clip(s.target, 0, u - 1)
    seen_by_own = seen[:, t.side, :]  # (N, U observer's side, U)
    tgt_seen = np.take_along_axis(seen_by_own, target[:, :, None], axis=2)[:, :, 0]
    tgt_dist = np.take_along_axis(dist, target[:, :, None], axis=2)[:, :, 0]
    fighter = (t.kind == FIGHTER)[None, :]
    fire_f = fighter & ready & (s.mode == ATTACK) & (s.target >= 0) & _gather(s.alive, target)
    fire_f &= tgt_seen & (tgt_dist <= t.w_range[t.weapon][None, :])
    enemy_fighter = (t.side[:, None] != t.side[None, :]) & (t.kind == FIGHTER)[None, :]
    cand = enemy_fighter[None] & seen_by_own & (dist <= t.w_range[SAM])
    sam_target = np.argmin(np.where(cand, dist, np.inf), axis=2)
    fire_s = ~fighter & ready & cand.any(axis=2)
    return fire_f | fire_s, np.where(fire_f, target, sam_target)


def launch(t: Tables, s: FleetState, fire: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Put the requested launches into free missile slots, unit order first; launches beyond
    the free slots wait (no ammunition spent, no cooldown). Returns the (N, U) launched."""
    rank = np.cumsum(fire, axis=1) - 1
    free = np.argsort(s.m_active, axis=1, kind="stable")  # free slots first, in slot order
    n_free = (~s.m_active).sum(axis=1, keepdims=True)
    fired = fire & (rank < n_free)
    g, shooter = np.nonzero(fired)
    if g.size == 0:
        return fired
    slot = free[g, rank[g, shooter]]
    victim = target[g, shooter]
    dx, dy = s.x[g, victim] - s.x[g, shooter], s.y[g, victim] - s.y[g, shooter]
    d = np.hypot(dx, dy)
    weapon = t.weapon[shooter]
    aspect = np.abs(wrap(s.heading[g, victim] - np.arctan2(dy, dx)))
    s.m_active[g, slot] = True
    s.m_x[g, slot], s.m_y[g, slot] = s.x[g, shooter], s.y[g, shooter]
    s.m_target[g, slot], s.m_shooter[g, slot] = victim, shooter
    s.m_time[g, slot] = d / t.w_speed[weapon]
    s.m_p_kill[g, slot] = kill_probability(t, weapon, d, aspect)
    s.m_kind[g, slot] = weapon
    s.ammo[g, shooter] -= 1
    s.cooldown[g, shooter] = t.interval[shooter]
    return fired


def fly(t: Tables, s: FleetState, dt: float, uniform: np.ndarray) -> None:
    """Missiles home on their targets for ``dt`` [s] so as to arrive when ``m_time`` reaches
    0; at impact a missile hits an alive target if ``uniform < p_kill`` (times the decoy
    factor of its kind when the target is avoiding with a decoy out). A hit adds one to the
    target's ``hits``; a unit dies at its hit points. ``uniform`` (N, M) in [0, 1)."""
    active = s.m_active
    tgt = np.clip(s.m_target, 0, s.x.shape[1] - 1)
    frac = np.where(s.m_time > dt, dt / np.maximum(s.m_time, dt), 1.0)
    s.m_x[...] = np.where(active, s.m_x + (_gather(s.x, tgt) - s.m_x) * frac, s.m_x)
    s.m_y[...] = np.where(active, s.m_y + (_gather(s.y, tgt) - s.m_y) * frac, s.m_y)
    s.m_time[...] = np.where(active, s.m_time - dt, s.m_time)
    impact = active & (s.m_time <= IMPACT_EPS)
    decoyed = (_gather(s.mode, tgt) == AVOID) & (_gather(s.decoy_time, tgt) > 0)
    p = s.m_p_kill * np.where(decoyed, t.w_decoy[s.m_kind], 1.0)
    hit = impact & _gather(s.alive, tgt) & (uniform < p)
    s.m_active[...] = active & ~impact
    g, m = np.nonzero(hit)
    np.add.at(s.hits, (g, tgt[g, m]), 1)
    s.alive[...] = s.alive & (s.hits < t.hit_points[None, :])
