"""Geometry shared by reward terms: target distances, height offsets, action channels, yaw."""

from __future__ import annotations

import numpy as np

from uavspec.errors import CompatibilityError, did_you_mean
from uavspec.sim.types import BodyState, Frame, GameResult, SceneInfo, Transition


def target_distance(frame: Frame) -> np.ndarray:
    """(N,) Euclidean distance ``d = |p - target|`` [m] of each env's body to its target."""
    return frame.target_distance


def height_offset(frame: Frame) -> np.ndarray:
    """(N,) signed height above the target ``dz = z - z_target`` [m]."""
    return frame.body.position[:, 2] - frame.target[:, 2]


def yaw(frame: Frame) -> np.ndarray:
    """(N,) heading [rad] in (-pi, pi] from the body attitude (ZYX Euler yaw)."""
    return frame.yaw


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap angles [rad] into [-pi, pi)."""
    return np.mod(angle + np.pi, 2.0 * np.pi) - np.pi


def channel_index(scene: SceneInfo, channel: str, term: str) -> int:
    """Index of action ``channel`` in ``scene.action_names``; a missing one is an error."""
    if channel not in scene.action_names:
        raise CompatibilityError(
            f"reward term {term!r}: channel must be one of the dynamics' action channels "
            f"{list(scene.action_names)}, but got channel={channel!r}"
            f"{did_you_mean(channel, scene.action_names)}"
        )
    return scene.action_names.index(channel)


def event_penalty(event: np.ndarray) -> np.ndarray:
    """(N,) float64: ``-1`` where the (N,) bool ``event`` holds, else ``0``."""
    if not np.count_nonzero(event):  # the usual step: np.where's zeros, at a third the cost
        return np.zeros(event.shape)
    return np.where(event, -1.0, 0.0)


def game_result(transition: Transition, term: str) -> GameResult:
    """The game's outcome of ``transition``; a ``ValueError`` in the one-agent simulator."""
    if transition.game is None:
        raise ValueError(
            f"reward term {term!r} reads the game's outcome, which only the multi-agent game "
            "has (uavspec.envs.game.BatchedGame); the one-agent simulator gives none"
        )
    return transition.game


def other_agent(frame: Frame, other: str, term: str) -> BodyState:
    """The body of agent ``other`` in ``frame``; a ``ValueError`` when the frame lacks it."""
    if frame.others is None or other not in frame.others:
        raise ValueError(f"{term} reads agent {other!r}, but the frame does not hold it")
    return frame.others[other]


SELF = "self"
"""The body name of the agent whose reward (or observation) it is: ``frame.body``."""

TARGET = "target"
"""The body name of the scenario's target, at rest (:data:`uavspec.sensors.relative.TARGET`)."""


def body_at(frame: Frame, name: str, term: str) -> tuple[np.ndarray, np.ndarray]:
    """(N, 3) position [m] and velocity [m/s], world frame, of the body ``name`` in ``frame``:
    ``self`` (``frame.body``), ``target`` (``frame.target``, velocity 0) or another agent of
    the game (``frame.others[name]``); a ``ValueError`` naming ``term`` when the frame lacks
    it."""
    if name == SELF:
        return frame.body.position, frame.body.velocity
    if name == TARGET:
        return frame.target, np.zeros_like(frame.body.velocity)
    if frame.others is None or name not in frame.others:
        known = [SELF, TARGET, *sorted(frame.others or {})]
        raise ValueError(
            f"{term} reads body {name!r}, but the frame has {', '.join(map(repr, known))}"
            f"{did_you_mean(name, known)} (other agents need the game env, "
            "uavspec.envs.game.BatchedGame)"
        )
    body = frame.others[name]
    return body.position, body.velocity


def between_offsets(frame: Frame, between: tuple[str, str], term: str) -> tuple[np.ndarray, ...]:
    """``(d, w)``, (N, 3) each, world frame, for ``between = (a, b)``: the offset
    ``d = p_b - p_a`` [m] and the closing velocity ``w = v_a - v_b`` [m/s]."""
    p_a, v_a = body_at(frame, between[0], term)
    p_b, v_b = body_at(frame, between[1], term)
    return p_b - p_a, v_a - v_b
