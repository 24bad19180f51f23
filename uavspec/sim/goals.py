"""Goal choice: a tuple action (one of K named goal points x a Box) turned into the heading
channel of the dynamics (:class:`~uavspec.spec.scenario.GoalChoice`).

An agent's *flat* action is ``(N, 1 + C)``: column 0 the goal index in ``{0..K-1}`` (a float
holding an integer), then its C Box channels in the dynamics' order without ``heading``. At a
decision the chosen goal ``g`` gives ``heading = atan2(g_y - p_y, g_x - p_x) / pi`` in
[-1, 1] from the positions at the decision's start (``p`` the agent's; an agent at its goal
keeps its heading), so the dynamics (``fixed_wing_planar``, ``control: heading``) fly it with
their heading autopilot. Goal points (``Goal``): a body (``target`` or an agent), or the point
``behind`` metres behind it away from ``toward`` (:func:`point_behind`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the spec's models import the reward terms, which import this module
    from uavspec.spec.scenario import Goal, GoalChoice

HEADING = "heading"
"""The dynamics' channel a goal choice drives."""


def point_behind(leader: np.ndarray, toward: np.ndarray, distance: float) -> np.ndarray:
    """(N, 3) ``leader - distance * u``, ``u = (toward - leader) / |toward - leader|`` (``u = 0``
    where the two coincide): the point ``distance`` [m] behind ``leader`` on the line from
    ``toward`` through it (Källström & Heintz 2020's formation reference point)."""
    line = toward - leader
    length = np.sqrt(np.sum(line * line, axis=1, keepdims=True))
    u = np.divide(line, length, out=np.zeros_like(line), where=length > 0)
    return leader - distance * u


def goal_point(goal: Goal, positions: Mapping[str, np.ndarray]) -> np.ndarray:
    """(N, 3) where ``goal`` is, from ``positions`` (body name -> (N, 3), ``target`` too)."""
    at = positions[goal.body]
    if goal.behind == 0.0:
        return at
    return point_behind(at, positions[goal.toward], goal.behind)


def box_channels(action_names: Sequence[str]) -> tuple[str, ...]:
    """The Box channels of a goal-choice agent: the dynamics' channels without ``heading``."""
    return tuple(n for n in action_names if n != HEADING)


def goal_indices(flat: np.ndarray, count: int, agent: str) -> np.ndarray:
    """(N,) int64 goal indices of the flat actions (N, 1 + C); a ``ValueError`` for a value
    that is no integer in ``[0, count)``."""
    index = flat[:, 0]
    bad = ~np.isfinite(index) | (index < 0) | (index > count - 1) | (index != np.round(index))
    if bad.any():
        raise ValueError(
            f"goal index of {agent!r} must be an integer in [0, {count - 1}], but got "
            f"{index[bad][:4].tolist()}"
        )
    return index.astype(np.int64)


def dynamics_action(
    choice: GoalChoice,
    action_names: Sequence[str],
    flat: np.ndarray,
    position: np.ndarray,
    yaw: np.ndarray,
    positions: Mapping[str, np.ndarray],
    agent: str,
) -> np.ndarray:
    """(N, A) the dynamics' action of one agent's flat goal-choice action (N, 1 + C), its
    position (N, 3) and heading ``yaw`` (N,) [rad] at the decision's start, ``positions``
    every body's (:func:`goal_point`)."""
    n = flat.shape[0]
    width = len(action_names)
    if flat.shape != (n, width):
        raise ValueError(
            f"action of {agent!r} must have shape (N, {width}) (a goal index, then "
            f"{', '.join(box_channels(action_names))}), but got {flat.shape}"
        )
    index = goal_indices(flat, len(choice.goals), agent)
    points = np.stack([goal_point(g, positions) for g in choice.goals], axis=1)  # (N, K, 3)
    chosen = points[np.arange(n), index]
    dx, dy = chosen[:, 0] - position[:, 0], chosen[:, 1] - position[:, 1]
    at_goal = (dx == 0.0) & (dy == 0.0)
    heading = np.where(at_goal, yaw, np.arctan2(dy, dx)) / np.pi
    out = np.empty((n, width))
    h = list(action_names).index(HEADING)
    out[:, h] = np.minimum(np.maximum(heading, -1.0), 1.0)
    others = [k for k in range(width) if k != h]
    out[:, others] = flat[:, 1:]
    return out


def flat_action(index: np.ndarray, box: np.ndarray) -> np.ndarray:
    """The flat action (N, 1 + C) of goal indices (N,) and Box channels (N, C)."""
    index = np.asarray(index, dtype=np.float64).reshape(-1, 1)
    box = np.asarray(box, dtype=np.float64).reshape(index.shape[0], -1)
    return np.concatenate([index, box], axis=1)


__all__ = [
    "HEADING",
    "box_channels",
    "dynamics_action",
    "flat_action",
    "goal_indices",
    "goal_point",
    "point_behind",
]
