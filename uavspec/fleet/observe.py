"""What one side sees of N fleet games: entity features, game scalars and action masks.

>>> obs = observe(game, state, side=1, detected=sim.detected(game, state))
>>> obs.entities.shape                       # (N, 2 * U_side, ENTITY_FEATURES)

Everything is in the side's own frame: blue's view is the world turned by 180° (x, y -> -x, -y,
heading + π), so each side's half of the map is x < 0. Entity features, in
:data:`ENTITY_FEATURE_NAMES` order (all in [-1, 1]): kind one-hot (3), role one-hot (4),
``own`` (1 own, 0 enemy), x / w, y / w, cos and sin of the heading, speed / its kind's top
speed, hits / hit points, and for own units only (zeros for an enemy's) ammunition / its start,
decoys / their start, cooldown / the fire interval and the mode one-hot (T); then, for every
seen unit, ``decoy`` (a decoy out), ``incoming`` (missiles flying at it, min(count, 4) / 4) and
``alive``. Scalars, in :data:`SCALAR_NAMES` order: the time left / the time limit, the score
difference and each side's score over ``(1 + loss_factor) ·`` a side's points, own and enemy
carriers, destroyers and fighters alive as fractions, own and enemy missiles in flight / slots.

:func:`observe` runs a compiled kernel (:mod:`._observe_kernel`, the same numbers bit for bit)
unless the simulator backend is ``"numpy"`` (:mod:`uavspec.sim._jit`).
"""

from __future__ import annotations

import numpy as np

from uavspec.fleet import _observe_kernel
from uavspec.fleet._tables import tables
from uavspec.fleet.config import FleetGame
from uavspec.fleet.sim import attack_allowed, kernel_tables, unit_allowed
from uavspec.fleet.types import (
    CARRIER,
    DESTROYER,
    FIGHTER,
    MACRO_ACTIONS,
    ROLES,
    UNIT_KINDS,
    FleetObservation,
    FleetState,
)
from uavspec.sim import _jit

__all__ = [
    "ENTITY_FEATURES",
    "ENTITY_FEATURE_NAMES",
    "SCALAR_FEATURES",
    "SCALAR_NAMES",
    "observe",
    "sample_commands",
]

ENTITY_FEATURE_NAMES: tuple[str, ...] = (
    *(f"kind_{k}" for k in UNIT_KINDS),
    *(f"role_{r}" for r in ROLES),
    "own",
    "x",
    "y",
    "cos_heading",
    "sin_heading",
    "speed",
    "hits",
    "ammo",
    "decoys",
    "cooldown",
    *(f"mode_{a}" for a in MACRO_ACTIONS),
    "decoy",
    "incoming",
    "alive",
)
SCALAR_NAMES: tuple[str, ...] = (
    "time_left",
    "score_difference",
    "own_score",
    "enemy_score",
    "own_carriers",
    "own_destroyers",
    "own_fighters",
    "enemy_carriers",
    "enemy_destroyers",
    "enemy_fighters",
    "own_missiles",
    "enemy_missiles",
)
ENTITY_FEATURES = len(ENTITY_FEATURE_NAMES)
"""F, the same for every game."""
SCALAR_FEATURES = len(SCALAR_NAMES)
"""S, the same for every game."""

_INCOMING_CAP = 4


def _ratio(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.where(b > 0, a / np.maximum(b, 1e-12), 0.0)


def _entities(game: FleetGame, s: FleetState, side: int, order: np.ndarray) -> np.ndarray:
    """(N, U, F) features of the units in ``order`` (own first), unmasked."""
    t = tables(game)
    n, u = s.x.shape
    sign = -1.0 if side == 1 else 1.0
    own = (t.side == side)[order]
    ownf = own[None, :, None].astype(np.float64)
    kind, role = t.kind[order], t.role[order]
    x, y, h = s.x[:, order], s.y[:, order], s.heading[:, order] + (np.pi if side == 1 else 0.0)
    incoming = np.zeros((n, u))
    g, m = np.nonzero(s.m_active)
    np.add.at(incoming, (g, s.m_target[g, m]), 1.0)
    incoming = np.minimum(incoming[:, order], _INCOMING_CAP) / _INCOMING_CAP
    rep = np.broadcast_to
    cols = [
        rep(np.eye(len(UNIT_KINDS))[kind], (n, u, len(UNIT_KINDS))),
        rep(np.eye(len(ROLES))[role], (n, u, len(ROLES))),
        rep(ownf, (n, u, 1)),
        np.stack([sign * x / game.half_width, sign * y / game.half_width], -1),
        np.stack([np.cos(h), np.sin(h)], -1),
        (s.speed[:, order] / t.speed_max[order])[..., None],
        (s.hits[:, order] / t.hit_points[order])[..., None],
        ownf * _ratio(s.ammo[:, order], t.ammo[order])[..., None],
        ownf * _ratio(s.decoys[:, order], t.decoys[order])[..., None],
        ownf * (s.cooldown[:, order] / t.interval[order])[..., None],
        ownf * np.eye(len(MACRO_ACTIONS))[s.mode[:, order]],
        (s.decoy_time[:, order] > 0)[..., None],
        incoming[..., None],
        s.alive[:, order][..., None],
    ]
    return np.concatenate([np.asarray(c, np.float64) for c in cols], axis=-1)


def _scalars(game: FleetGame, s: FleetState, side: int) -> np.ndarray:
    """(N, S) game scalars from ``side``'s point of view."""
    t = tables(game)
    norm = (1.0 + game.score.loss_factor) * t.points[t.side == 0].sum()
    own_score, enemy_score = s.score[:, side], s.score[:, 1 - side]
    cols = [
        np.maximum(game.time_limit - s.time, 0.0) / game.time_limit,
        np.clip((own_score - enemy_score) / norm, -1.0, 1.0),
        own_score / norm,
        enemy_score / norm,
    ]
    for k in (side, 1 - side):
        for kind in (CARRIER, DESTROYER, FIGHTER):
            units = (t.side == k) & (t.kind == kind)
            cols.append(_ratio(s.alive[:, units].sum(axis=1), np.full(1, units.sum())))
    shooter_side = t.side[np.clip(s.m_shooter, 0, t.side.size - 1)]
    for k in (side, 1 - side):
        cols.append((s.m_active & (shooter_side == k)).sum(axis=1) / game.max_missiles)
    return np.stack(cols, axis=1)


def observe(
    game: FleetGame, state: FleetState, side: int, detected: np.ndarray
) -> FleetObservation:
    """``side``'s (0 red, 1 blue) :class:`FleetObservation` of N games; ``detected`` (N, 2, U)
    from :func:`uavspec.fleet.sim.detected`. Masks follow the rules of
    :func:`~uavspec.fleet.sim.unit_allowed` and :func:`~uavspec.fleet.sim.attack_allowed`, so
    every command they allow is carried out by :func:`~uavspec.fleet.sim.transition`."""
    if side not in (0, 1):
        raise ValueError(f"side must be 0 (red) or 1 (blue), but got side={side}")
    if _jit.backend() == "numba":
        return _compiled_observe(game, state, side, detected)
    t = tables(game)
    us = t.u_side
    order = np.concatenate([np.arange(us) + side * us, np.arange(us) + (1 - side) * us])
    seen = detected[:, side, order]
    entity_mask = np.concatenate([state.alive[:, order[:us]], seen[:, us:]], axis=1)
    entities = _entities(game, state, side, order) * entity_mask[..., None]
    unit_mask = unit_allowed(game, state, side, detected)
    type_mask = unit_mask.any(axis=2)
    type_mask[:, 0] = True
    return FleetObservation(
        entities=entities.astype(np.float32),
        entity_mask=entity_mask,
        scalars=_scalars(game, state, side).astype(np.float32),
        type_mask=type_mask,
        unit_mask=unit_mask,
        target_mask=attack_allowed(game, state, side, detected),
    )


def _compiled_observe(
    game: FleetGame, s: FleetState, side: int, detected: np.ndarray
) -> FleetObservation:
    """:func:`observe` by :func:`_observe_kernel.observation`."""
    k = kernel_tables(game)
    units = (s.x, s.y, s.heading, s.speed, s.alive, s.hits, s.mode, s.ammo, s.decoys, s.cooldown)
    rest = (s.decoy_time, s.m_active, s.m_target, s.m_shooter, s.time, s.score)
    seen = np.ascontiguousarray(detected)
    return FleetObservation(
        *_observe_kernel.observation(k.params, k.ints, k.floats, side, seen, *units, *rest)
    )


def _pick(mask: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A uniformly random True index along the last axis of ``mask`` (0 where none is)."""
    return np.argmax(np.where(mask, rng.random(mask.shape) + 1.0, 0.0), axis=-1)


def sample_commands(obs: FleetObservation, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) int64 random commands that ``obs``'s masks allow: a type uniform among the
    allowed ones, then a unit and (for ``attack``) a target uniform among the allowed (the
    target head is 0 when the unit has none: it is ignored then). Draws a fixed shape per call.
    """
    rows = np.arange(obs.type_mask.shape[0])
    typ = _pick(obs.type_mask, rng)
    unit = _pick(obs.unit_mask[rows, typ], rng)
    target = _pick(obs.target_mask[rows, unit], rng)
    return np.stack([typ, unit, target], axis=1).astype(np.int64)
