"""The fleet game's shared vocabulary: unit kinds, macro-actions, the state and the observation.

One game is two identical sides (``red`` = side 0, ``blue`` = side 1). Each side's units sit in
a fixed order, the same for both sides and every game: its carrier(s), then its destroyers,
then its fighters grouped by role (``air_to_air``, ``air_defence``, ``air_to_surface``). A
game's U units are side 0's ``U_side`` units followed by side 1's, so unit ``i`` of red and
unit ``U_side + i`` of blue play the same part. Every array of a state is batched over N
games in front.

A side acts once per decision step with one *command* ``(type, unit, target)`` (int64 each),
chosen in that order (Song et al. 2023, Sec. 1.2): the macro-action type, the own unit that
carries it out (an index in ``[0, U_side)`` of the side's own units) and, for ``attack``, the
enemy unit attacked (an index in ``[0, U_side)`` of the enemy's units); heads that a type does
not use are ignored. A unit keeps executing its last macro-action until it is given another
or the one it executes ends (a dead target, no ammunition: it falls back to ``patrol``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

SIDES: tuple[str, str] = ("red", "blue")
"""Side names, side 0 first."""

UNIT_KINDS: tuple[str, ...] = ("carrier", "destroyer", "fighter")
"""``kind`` codes of :class:`FleetState`: 0 carrier, 1 destroyer, 2 fighter."""

CARRIER, DESTROYER, FIGHTER = 0, 1, 2

ROLES: tuple[str, ...] = ("none", "air_to_air", "air_defence", "air_to_surface")
"""``role`` codes: ships have role 0; fighters 1-3."""

MACRO_ACTIONS: tuple[str, ...] = (
    "none",
    "low_speed",
    "accelerate",
    "decelerate",
    "avoid",
    "attack",
    "return",
    "patrol",
    "ship_turn_left",
    "ship_turn_right",
    "ship_speed_up",
    "ship_speed_down",
)
"""Command types, in code order. ``none`` leaves every unit as it is. Fighters take
``low_speed`` (fly on at the low patrol speed), ``accelerate`` / ``decelerate`` (change speed
by one step, keep heading), ``avoid`` (steer 90° away from the nearest threat and drop a decoy,
Table 1's "steer 90°"), ``attack`` (fly at the target and fire when in range), ``return``
(fly back to the own carrier) and ``patrol`` (fly to the side's octagonal patrol area and
circle it); ships take ``ship_*`` (turn by one heading step, change speed by one step).
Fighters' codes are 1-7, ships' 8-11."""

FIGHTER_ACTIONS = tuple(range(1, 8))
SHIP_ACTIONS = tuple(range(8, 12))
ATTACK = MACRO_ACTIONS.index("attack")
PATROL = MACRO_ACTIONS.index("patrol")


@dataclass(frozen=True)
class FleetState:
    """N games of U units and M missile slots; positions [m] in the world frame, x east.

    Units (N, U): ``x``, ``y`` [m], ``heading`` [rad, from +x counter-clockwise], ``speed``
    [m/s], ``alive`` bool, ``hits`` int (damage taken; a ship sinks at its hit points),
    ``mode`` int (the macro-action executed, a :data:`MACRO_ACTIONS` code), ``target`` int
    (the attacked enemy unit as a game-wide unit index, -1 none), ``ammo`` int (missiles
    left), ``decoys`` int, ``cooldown`` [s] until the unit may fire again, ``order_heading``
    [rad] (a ship's ordered heading, which it turns toward; a fighter's own heading),
    ``decoy_time`` [s] the dropped decoy stays active. ``kind`` and
    ``role`` (U,) and ``side`` (U,) are the same in every game.

    Missiles (N, M): ``m_active`` bool, ``m_x``, ``m_y`` [m], ``m_target`` int (unit index),
    ``m_shooter`` int (unit index), ``m_time`` [s] to impact, ``m_p_kill`` the kill
    probability fixed at launch (range and aspect), ``m_kind`` int (0 air-to-air, 1
    anti-ship, 2 surface-to-air).

    Game (N,): ``time`` [s], ``score`` (N, 2) float per side, ``done`` bool, ``winner`` int
    (0 red, 1 blue, 2 draw, -1 running).
    """

    kind: np.ndarray
    role: np.ndarray
    side: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    alive: np.ndarray
    hits: np.ndarray
    mode: np.ndarray
    target: np.ndarray
    ammo: np.ndarray
    decoys: np.ndarray
    cooldown: np.ndarray
    order_heading: np.ndarray
    decoy_time: np.ndarray
    m_active: np.ndarray
    m_x: np.ndarray
    m_y: np.ndarray
    m_target: np.ndarray
    m_shooter: np.ndarray
    m_time: np.ndarray
    m_p_kill: np.ndarray
    m_kind: np.ndarray
    time: np.ndarray
    score: np.ndarray
    done: np.ndarray
    winner: np.ndarray


class FleetObservation(NamedTuple):
    """What one side sees of N games, in its own frame (its half of the map is x < 0 for both
    sides: blue's view is the world turned by 180°, so one network plays either side).

    ``entities`` (N, 2·U_side, F) float32: the side's own units first (its unit order), then
    the enemy's; ``entity_mask`` (N, 2·U_side) bool: an own unit alive, an enemy unit alive
    and detected (features of masked entities are zeros). ``scalars`` (N, S) float32: game
    facts (time left, the score difference, ...). Action masks, True = allowed:
    ``type_mask`` (N, T); ``unit_mask`` (N, T, U_side) the own units that may carry out each
    type; ``target_mask`` (N, U_side, U_side) the enemy units each own unit may attack. Every
    type allowed by ``type_mask`` has at least one unit, and ``attack`` at least one unit with
    a target; ``none`` is always allowed.
    """

    entities: np.ndarray
    entity_mask: np.ndarray
    scalars: np.ndarray
    type_mask: np.ndarray
    unit_mask: np.ndarray
    target_mask: np.ndarray


Commands = np.ndarray
"""One side's commands in N games: (N, 3) int64 columns ``type, unit, target``."""
