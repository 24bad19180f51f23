"""Newton-Euler rigid body with a diagonal inertia, integrated by semi-implicit Euler.

One step of ``h`` seconds (world force ``F``, body torque ``τ``, ``J = diag(inertia)``)::

    v' = v + F / m h                    p' = p + v' h
    ω̇  = J⁻¹ (τ - ω × J ω)              ω' = ω + ω̇ h
    q' = normalize(q ⊗ exp(ω' h / 2))

Velocities are updated first and the positions and attitude use the new ones, which keeps the
scheme stable for oscillators and conserves energy on average (symplectic Euler).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from uavspec.sim.rotation import cross, quat_integrate


class RigidBody(NamedTuple):
    """Rigid-body state, each (N, ...): world position/velocity, attitude, body rates."""

    position: np.ndarray  # (N, 3) m
    velocity: np.ndarray  # (N, 3) m/s
    quaternion: np.ndarray  # (N, 4) body -> world
    angular_velocity: np.ndarray  # (N, 3) rad/s, body


def rigid_body_step(
    body: RigidBody,
    force: np.ndarray,
    torque: np.ndarray,
    mass: float,
    inertia: np.ndarray,
    h: float,
) -> tuple[RigidBody, np.ndarray]:
    """Advance ``body`` by ``h`` s under ``force`` (N, 3) [N, world] and ``torque`` (N, 3)
    [N m, body]; also returns the angular acceleration ω̇ (N, 3) [rad/s^2] of the step."""
    velocity = body.velocity + force * (h / mass)
    omega = body.angular_velocity
    angular_accel = (torque - cross(omega, inertia * omega)) / inertia
    omega = omega + angular_accel * h
    new = RigidBody(
        position=body.position + velocity * h,
        velocity=velocity,
        quaternion=quat_integrate(body.quaternion, omega, h),
        angular_velocity=omega,
    )
    return new, angular_accel
