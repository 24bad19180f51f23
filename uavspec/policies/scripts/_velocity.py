"""World-frame velocity set-points -> the action channels of a velocity-controlled agent.

Two dynamics take velocity commands (``vx, vy, vz, yaw_rate``, each in [-1, 1]):

- ``point_mass`` with ``control: velocity``: ``v_sp = R_yaw (u_vx, u_vy, u_vz) max_speed``,
  ``R_yaw`` the heading's rotation (``frame: heading``) or the identity (``frame: world``);
  its full speed is ``max_speed`` in any direction.
- ``quadrotor`` with ``control: velocity``: ``v_sp = (R_yaw (u_vx, u_vy) max_speed_xy,
  u_vz max_speed_z)``, the heading frame always, the horizontal norm capped at
  ``max_speed_xy``; its full speed along a direction is the largest that keeps both limits.

The heading ``yaw`` is read from the body's attitude, so a body-frame command is the world
velocity turned by ``-yaw``. ``yaw_rate`` is always 0 (the scripts hold their heading).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uavspec.errors import UavspecError
from uavspec.policies.facts import AgentFacts
from uavspec.sim.rotation import quat_yaw, rotate_by_yaw
from uavspec.sim.types import BodyState

VELOCITY_CHANNELS = ("vx", "vy", "vz", "yaw_rate")
"""The action channels a script commands, in order."""

_TINY = 1e-9


@dataclass(frozen=True)
class VelocityChannels:
    """How one agent's channels command a velocity: ``heading`` (commands in the yaw frame),
    ``max_xy`` / ``max_z`` [m/s] at a command of 1, and ``round`` (one speed limit in every
    direction: the point mass) or a horizontal and a vertical limit (the quadrotor)."""

    heading: bool
    max_xy: float
    max_z: float
    round: bool

    @staticmethod
    def of(facts: AgentFacts, script: str) -> VelocityChannels:
        """The channels of ``facts``' agent; a control mode no script can command raises
        :class:`~uavspec.errors.UavspecError` naming the agent, the script and the mode."""
        c = facts.dynamics
        if facts.control == "velocity" and facts.scene.action_names == VELOCITY_CHANNELS:
            if facts.kind == "point_mass":
                return VelocityChannels(c.frame == "heading", c.max_speed, c.max_speed, True)
            if facts.kind == "quadrotor":
                return VelocityChannels(True, c.max_speed_xy, c.max_speed_z, False)
        raise UavspecError(
            f"script {script!r} cannot drive agent {facts.name!r}: its dynamics {facts.kind!r}"
            f" use control {facts.control!r} (channels {', '.join(facts.scene.action_names)});"
            " scripts command velocity set-points: point_mass or quadrotor with control: velocity"
        )

    def full_speed(self, direction: np.ndarray) -> np.ndarray:
        """(N,) the largest speed [m/s] along the unit world ``direction`` (N, 3)."""
        if self.round:
            return np.full(direction.shape[0], self.max_xy)
        horizontal = np.hypot(direction[:, 0], direction[:, 1])
        vertical = np.abs(direction[:, 2])
        return np.minimum(
            self.max_xy / np.maximum(horizontal, _TINY), self.max_z / np.maximum(vertical, _TINY)
        )

    def command(self, velocity: np.ndarray, body: BodyState) -> np.ndarray:
        """(N, 4) actions in [-1, 1] for the world velocity set-points (N, 3) [m/s]; components
        beyond a limit are clipped channel by channel."""
        v = np.asarray(velocity, dtype=np.float64)
        if self.heading:
            v = rotate_by_yaw(v, -quat_yaw(body.attitude))
        out = np.zeros((v.shape[0], len(VELOCITY_CHANNELS)))
        out[:, :2] = v[:, :2] / self.max_xy
        out[:, 2] = v[:, 2] / self.max_z
        return np.clip(out, -1.0, 1.0)


def along(vector: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """``speed`` (N,) [m/s] along ``vector`` (N, 3); zero where the vector is (near) zero."""
    norm = np.linalg.norm(vector, axis=1)
    scale = np.where(norm > _TINY, speed / np.maximum(norm, _TINY), 0.0)
    return vector * scale[:, None]


def unit(vector: np.ndarray) -> np.ndarray:
    """Rows of ``vector`` (N, 3) scaled to length 1; zero rows stay zero."""
    return along(vector, np.ones(vector.shape[0]))
