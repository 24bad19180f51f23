"""Compiled fleet observation (numba): one side's entity features, scalars and action masks,
one game at a time.

:func:`uavspec.fleet.observe.observe`'s arithmetic term by term and in its order (each feature
in float64, times the entity mask, rounded to float32 once; the cosines and sines from the C
library, as numpy's), so the arrays are the reference's bit for bit. Feature columns follow
:data:`~uavspec.fleet.observe.ENTITY_FEATURE_NAMES` (the ``E_*`` constants, checked against it
by the tests), scalars :data:`~uavspec.fleet.observe.SCALAR_NAMES`.
"""

from __future__ import annotations

import math

import numpy as np

from uavspec.fleet._step_kernel import (
    F_INTERVAL,
    F_SPEED_MAX,
    HALF_WIDTH,
    I_AMMO,
    I_DECOYS,
    I_HIT_POINTS,
    I_KIND,
    I_ROLE,
    I_SIDE,
    INCOMING_CAP,
    MAX_MISSILES,
    N_KINDS,
    N_ROLES,
    SCORE_NORM,
    TIME_LIMIT,
    T,
    _clip,
    _maximum,
    command_masks,
)
from uavspec.fleet.types import CARRIER, DESTROYER, FIGHTER
from uavspec.sim._jit import njit

E_KIND = 0
E_ROLE = E_KIND + N_KINDS
E_OWN = E_ROLE + N_ROLES
E_X, E_Y, E_COS, E_SIN, E_SPEED, E_HITS, E_AMMO, E_DECOYS, E_COOLDOWN = range(E_OWN + 1, E_OWN + 10)
E_MODE = E_COOLDOWN + 1
E_DECOY = E_MODE + T
E_INCOMING, E_ALIVE = E_DECOY + 1, E_DECOY + 2
F = E_ALIVE + 1
S = 12


@njit(inline=True)
def _ratio(a: float, b: float) -> float:
    """``observe._ratio`` of one value: a / b, 0 where b is 0."""
    return a / _maximum(b, 1e-12) if b > 0 else 0.0


@njit(inline=True)
def _entity(
    p: np.ndarray,
    ti: np.ndarray,
    tf: np.ndarray,
    g: int,
    unit: int,
    own: bool,
    side: int,
    mask: bool,
    incoming: float,
    x: np.ndarray,
    y: np.ndarray,
    heading: np.ndarray,
    speed: np.ndarray,
    alive: np.ndarray,
    hits: np.ndarray,
    mode: np.ndarray,
    ammo: np.ndarray,
    decoys: np.ndarray,
    cooldown: np.ndarray,
    decoy_time: np.ndarray,
    row: np.ndarray,
) -> None:
    """``row`` (F,) float32: the features of ``unit`` as ``side`` sees it, times ``mask``."""
    mf = 1.0 if mask else 0.0
    ownf = 1.0 if own else 0.0
    sign = -1.0 if side == 1 else 1.0
    h = heading[g, unit] + (np.pi if side == 1 else 0.0)
    for c in range(F):
        row[c] = np.float32(0.0 * mf)
    row[E_KIND + ti[I_KIND, unit]] = np.float32(1.0 * mf)
    row[E_ROLE + ti[I_ROLE, unit]] = np.float32(1.0 * mf)
    row[E_OWN] = np.float32(ownf * mf)
    row[E_X] = np.float32(sign * x[g, unit] / p[HALF_WIDTH] * mf)
    row[E_Y] = np.float32(sign * y[g, unit] / p[HALF_WIDTH] * mf)
    row[E_COS] = np.float32(math.cos(h) * mf)
    row[E_SIN] = np.float32(math.sin(h) * mf)
    row[E_SPEED] = np.float32(speed[g, unit] / tf[F_SPEED_MAX, unit] * mf)
    row[E_HITS] = np.float32(hits[g, unit] / ti[I_HIT_POINTS, unit] * mf)
    row[E_AMMO] = np.float32(ownf * _ratio(ammo[g, unit], ti[I_AMMO, unit]) * mf)
    row[E_DECOYS] = np.float32(ownf * _ratio(decoys[g, unit], ti[I_DECOYS, unit]) * mf)
    row[E_COOLDOWN] = np.float32(ownf * (cooldown[g, unit] / tf[F_INTERVAL, unit]) * mf)
    for a in range(T):
        row[E_MODE + a] = np.float32(ownf * (1.0 if mode[g, unit] == a else 0.0) * mf)
    row[E_DECOY] = np.float32((1.0 if decoy_time[g, unit] > 0 else 0.0) * mf)
    row[E_INCOMING] = np.float32(incoming * mf)
    row[E_ALIVE] = np.float32((1.0 if alive[g, unit] else 0.0) * mf)


@njit()
def observation(
    p: np.ndarray,
    ti: np.ndarray,
    tf: np.ndarray,
    side: int,
    detected: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    heading: np.ndarray,
    speed: np.ndarray,
    alive: np.ndarray,
    hits: np.ndarray,
    mode: np.ndarray,
    ammo: np.ndarray,
    decoys: np.ndarray,
    cooldown: np.ndarray,
    decoy_time: np.ndarray,
    m_active: np.ndarray,
    m_target: np.ndarray,
    m_shooter: np.ndarray,
    time: np.ndarray,
    score: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``side``'s observation of N games: entities (N, U, F) float32, entity_mask (N, U),
    scalars (N, S) float32, type_mask (N, T), unit_mask (N, T, U_side), target_mask
    (N, U_side, U_side); ``detected`` (N, 2, U) from :func:`_step_kernel.detect`."""
    n, u = x.shape
    us = u // 2
    entities = np.empty((n, u, F), np.float32)
    entity_mask = np.empty((n, u), np.bool_)
    scalars = np.empty((n, S), np.float32)
    type_mask = np.empty((n, T), np.bool_)
    unit_mask = np.empty((n, T, us), np.bool_)
    target_mask = np.empty((n, us, us), np.bool_)
    incoming = np.empty(u)
    for g in range(n):
        incoming[:] = 0.0
        for m in range(m_active.shape[1]):
            if m_active[g, m]:
                incoming[m_target[g, m]] += 1.0
        for e in range(u):
            own = e < us
            unit = side * us + e if own else (1 - side) * us + e - us
            mask = alive[g, unit] if own else detected[g, side, unit]
            entity_mask[g, e] = mask
            near = min(incoming[unit], INCOMING_CAP) / INCOMING_CAP
            _entity(
                p, ti, tf, g, unit, own, side, mask, near, x, y, heading, speed, alive, hits,
                mode, ammo, decoys, cooldown, decoy_time, entities[g, e],
            )  # fmt: skip
        _scalars(p, ti, side, g, alive, m_active, m_shooter, time, score, scalars[g])
        command_masks(ti, side, g, alive, ammo, detected, type_mask, unit_mask, target_mask)
    return entities, entity_mask, scalars, type_mask, unit_mask, target_mask


@njit(inline=True)
def _scalars(
    p: np.ndarray,
    ti: np.ndarray,
    side: int,
    g: int,
    alive: np.ndarray,
    m_active: np.ndarray,
    m_shooter: np.ndarray,
    time: np.ndarray,
    score: np.ndarray,
    row: np.ndarray,
) -> None:
    """``row`` (S,) float32: the game scalars of game ``g`` from ``side``'s point of view."""
    u = alive.shape[1]
    norm = p[SCORE_NORM]
    own_score, enemy_score = score[g, side], score[g, 1 - side]
    row[0] = np.float32(_maximum(p[TIME_LIMIT] - time[g], 0.0) / p[TIME_LIMIT])
    row[1] = np.float32(_clip((own_score - enemy_score) / norm, -1.0, 1.0))
    row[2] = np.float32(own_score / norm)
    row[3] = np.float32(enemy_score / norm)
    c = 4
    for k in (side, 1 - side):
        for kind in (CARRIER, DESTROYER, FIGHTER):
            count, up = 0, 0
            for v in range(u):
                if ti[I_SIDE, v] == k and ti[I_KIND, v] == kind:
                    count += 1
                    up += alive[g, v]
            row[c] = np.float32(_ratio(up, count))
            c += 1
    for k in (side, 1 - side):
        flying = 0
        for m in range(m_active.shape[1]):
            if m_active[g, m] and ti[I_SIDE, min(max(m_shooter[g, m], 0), u - 1)] == k:
                flying += 1
        row[c] = np.float32(flying / p[MAX_MISSILES])
        c += 1
