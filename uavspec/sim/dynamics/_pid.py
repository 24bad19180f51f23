"""Cascaded quadrotor controller as pure batched functions: velocity -> attitude -> rates.

Each loop runs at the inner step ``h`` of the quadrotor model::

    velocity   v_r  = shaped reference of v_sp (first order, τ_r, bounded acceleration)
               a    = a_r + k_p (v_r - v) + I_v + drag(v) / m       -> thrust axis z_d, |T|
    attitude   ω_sp = k_att e(z_b -> z_d) + ψ̇_sp R^T ẑ               (tilt error + heading rate)
    rates      α    = k_p (ω_sp - ω) + I_ω - k_d ω̇,   τ = J α + ω × J ω   -> mixer

Integrators store the integral *term* (already multiplied by its gain, in the loop's output
units) and are clamped to a limit (anti-windup)::

    I' = clip(I + k_i e h, -I_max, I_max),   u = k_p e + I'

The default gains suit the default 1 kg / 0.25 m airframe with 0.02 s motor lag; the loops are
nested a factor of three or more apart in bandwidth: rates ~20 rad/s (ζ ≈ 0.8 with the motor
lag), tilt ~6 rad/s, velocity ~2.5 rad/s. The reference model and the drag feed-forward keep
the velocity integrator for disturbances (wind), so steps do not overshoot.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from uavspec.sim.rotation import cross, rotate_transposed
from uavspec.spec.base import NonNegativeFloat, StrictModel

MIN_LIFT_FRACTION = 0.1
"""The velocity loop never asks for less than this fraction of g upwards (keeps a tilt defined)."""


class QuadrotorGains(StrictModel):
    """Cascaded PID gains, inertia-normalised (the rate loop outputs angular accelerations)."""

    reference_tau: NonNegativeFloat = Field(
        0.5, description="Time constant of the velocity reference model; 0 = raw steps [s]."
    )
    reference_accel: NonNegativeFloat = Field(
        4.0, description="Largest acceleration of the velocity reference [m/s^2]."
    )
    velocity_p_xy: NonNegativeFloat = Field(
        2.5, description="Horizontal velocity P gain [(m/s^2)/(m/s)]."
    )
    velocity_i_xy: NonNegativeFloat = Field(
        1.0, description="Horizontal velocity I gain [(m/s^2)/m]."
    )
    velocity_p_z: NonNegativeFloat = Field(4.0, description="Vertical velocity P gain [1/s].")
    velocity_i_z: NonNegativeFloat = Field(2.0, description="Vertical velocity I gain [1/s^2].")
    velocity_i_limit: NonNegativeFloat = Field(
        3.0, description="Clamp of each velocity integral term [m/s^2]."
    )
    drag_feedforward: float = Field(
        1.0,
        ge=0.0,
        le=1.0,
        description="Fraction of the modelled still-air drag at the measured velocity added to the "
        "velocity loop's acceleration [-].",
    )
    attitude_p: NonNegativeFloat = Field(6.0, description="Tilt (roll/pitch) P gain [(rad/s)/rad].")
    rate_p_xy: NonNegativeFloat = Field(
        20.0, description="Roll/pitch rate P gain [(rad/s^2)/(rad/s)]."
    )
    rate_i_xy: NonNegativeFloat = Field(10.0, description="Roll/pitch rate I gain [1/s^2].")
    rate_d_xy: NonNegativeFloat = Field(
        0.0, description="Roll/pitch rate D gain on the measured angular acceleration [-]."
    )
    rate_p_z: NonNegativeFloat = Field(6.0, description="Yaw rate P gain [(rad/s^2)/(rad/s)].")
    rate_i_z: NonNegativeFloat = Field(0.5, description="Yaw rate I gain [1/s^2].")
    rate_i_limit: NonNegativeFloat = Field(
        20.0, description="Clamp of each rate integral term [rad/s^2]."
    )

    @property
    def velocity_p(self) -> np.ndarray:
        return np.array([self.velocity_p_xy, self.velocity_p_xy, self.velocity_p_z])

    @property
    def velocity_i(self) -> np.ndarray:
        return np.array([self.velocity_i_xy, self.velocity_i_xy, self.velocity_i_z])

    @property
    def rate_p(self) -> np.ndarray:
        return np.array([self.rate_p_xy, self.rate_p_xy, self.rate_p_z])

    @property
    def rate_i(self) -> np.ndarray:
        return np.array([self.rate_i_xy, self.rate_i_xy, self.rate_i_z])

    @property
    def rate_d(self) -> np.ndarray:
        return np.array([self.rate_d_xy, self.rate_d_xy, 0.0])


def pi_step(
    error: np.ndarray,
    integral: np.ndarray,
    kp: np.ndarray,
    ki: np.ndarray,
    limit: float,
    h: float,
) -> tuple[np.ndarray, np.ndarray]:
    """One PI update over (N, 3) errors; returns ``(output, integral')`` (see module docstring)."""
    integral = np.clip(integral + ki * error * h, -limit, limit)
    return kp * error + integral, integral


def velocity_reference(
    reference: np.ndarray, setpoint: np.ndarray, tau: float, max_accel: float, h: float
) -> tuple[np.ndarray, np.ndarray]:
    """Shaped velocity reference (N, 3) [m/s] and its acceleration (N, 3) [m/s^2].

    A first-order model with a bounded rate, so the loop tracks a feasible trajectory and
    its integrators only see the disturbance (no overshoot from the rise)::

        a_r = clip_norm((v_sp - v_r) / τ_r, a_max),   v_r' = v_r + a_r h

    The step is limited to land on ``v_sp`` exactly (no chatter); ``τ_r = 0`` passes the
    setpoint through with ``a_r = 0``.
    """
    if tau == 0.0:
        return setpoint, np.zeros_like(setpoint)
    gap = setpoint - reference
    accel = gap / max(tau, h)
    norm = np.sqrt(accel[:, 0] ** 2 + accel[:, 1] ** 2 + accel[:, 2] ** 2)
    accel = accel * (np.minimum(norm, max_accel) / np.maximum(norm, 1e-12))[:, None]
    return reference + accel * h, accel


def thrust_direction(
    accel: np.ndarray, gravity: float, max_tilt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Specific thrust ``f = a + g ẑ`` (N, 3) [m/s^2], limited, and its unit direction (N, 3).

    ``f_z >= MIN_LIFT_FRACTION g``; the horizontal part is capped at ``f_z tan(max_tilt)`` so the
    thrust axis is never more than ``max_tilt`` [rad] from vertical.
    """
    fz = np.maximum(accel[:, 2] + gravity, MIN_LIFT_FRACTION * gravity)
    fxy = accel[:, :2]
    norm_xy = np.sqrt(fxy[:, 0] ** 2 + fxy[:, 1] ** 2)
    cap = fz * np.tan(max_tilt)
    fxy = fxy * (np.minimum(norm_xy, cap) / np.maximum(norm_xy, 1e-12))[:, None]
    f = np.concatenate([fxy, fz[:, None]], axis=1)
    return f, f / np.sqrt(f[:, 0] ** 2 + f[:, 1] ** 2 + f[:, 2] ** 2)[:, None]


def tilt_rate_setpoint(rotation: np.ndarray, z_desired: np.ndarray, kp: float) -> np.ndarray:
    """Body rates (N, 3) [rad/s] that turn the thrust axis ``z_b`` towards ``z_desired`` (world).

    Reduced-attitude error: the rotation vector from ``z_b`` to ``z_d``, in the body frame::

        e = atan2(|z_b × z_d|, z_b · z_d) R^T (z_b × z_d) / |z_b × z_d|,   ω_sp = k_p e

    ``e`` has no body-z component, so heading is left to the yaw-rate command.
    """
    z_body = rotation[:, :, 2]
    axis = cross(z_body, z_desired)
    sin_angle = np.sqrt(axis[:, 0] ** 2 + axis[:, 1] ** 2 + axis[:, 2] ** 2)
    cos_angle = (z_body * z_desired).sum(axis=1)
    angle = np.arctan2(sin_angle, cos_angle)
    scale = np.where(sin_angle > 1e-9, angle / np.maximum(sin_angle, 1e-9), 1.0)
    return kp * rotate_transposed(rotation, axis * scale[:, None])


def yaw_rate_feedforward(rotation: np.ndarray, yaw_rate: np.ndarray) -> np.ndarray:
    """Body rates (N, 3) [rad/s] of a pure heading rate ``ψ̇`` (N,) about world z: ``ψ̇ R^T ẑ``."""
    return rotation[:, 2, :] * yaw_rate[:, None]


def rate_loop(
    rate_sp: np.ndarray,
    omega: np.ndarray,
    angular_accel: np.ndarray,
    integral: np.ndarray,
    gains: QuadrotorGains,
    h: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Desired angular acceleration (N, 3) [rad/s^2] and the new rate integral.

    ``α_d = k_p (ω_sp - ω) + I' - k_d ω̇`` with ``ω̇`` the measured angular acceleration.
    """
    alpha, integral = pi_step(
        rate_sp - omega, integral, gains.rate_p, gains.rate_i, gains.rate_i_limit, h
    )
    return alpha - gains.rate_d * angular_accel, integral


def torque_command(alpha: np.ndarray, omega: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """Body torque (N, 3) [N m] for angular acceleration ``α``: ``τ = J α + ω × J ω``."""
    return inertia * alpha + cross(omega, inertia * omega)


__all__ = [
    "MIN_LIFT_FRACTION",
    "QuadrotorGains",
    "pi_step",
    "rate_loop",
    "thrust_direction",
    "tilt_rate_setpoint",
    "torque_command",
    "velocity_reference",
    "yaw_rate_feedforward",
]
