"""Rotor model of an X quadrotor: geometry, first-order motor lag, thrust and torque, mixer.

Rotor order and spin (PX4 quad X), FLU body frame, arm length ``L``, ``d = L / sqrt(2)``::

    i   position      x_i   y_i   spin s_i
    0   front right   +d    -d    +1 (counter-clockwise seen from above)
    1   rear left     -d    +d    +1
    2   front left    +d    +d    -1 (clockwise)
    3   rear right    -d    -d    -1

Rotor ``i`` at speed ``ω_i`` [rad/s] makes thrust ``T_i = k_f ω_i²`` along body +z and a drag
torque ``-s_i k_m ω_i²`` about body z (it pushes the airframe against its spin), so::

    T   = Σ T_i,   τ_x = Σ y_i T_i,   τ_y = -Σ x_i T_i,   τ_z = -κ Σ s_i T_i,   κ = k_m / k_f

The sign patterns are orthogonal, which makes the allocation inverse closed-form.
"""

from __future__ import annotations

import math

import numpy as np

ROTOR_X = np.array([1.0, -1.0, 1.0, -1.0])
"""sign(x_i) per rotor."""
ROTOR_Y = np.array([-1.0, 1.0, 1.0, -1.0])
"""sign(y_i) per rotor."""
ROTOR_SPIN = np.array([1.0, 1.0, -1.0, -1.0])
"""+1 counter-clockwise, -1 clockwise, seen from above."""


def motor_lag(
    speed: np.ndarray, command: np.ndarray, time_constant: float, dt: float
) -> np.ndarray:
    """(N, 4) rotor speeds after ``dt`` s of ``τ dω/dt = ω_cmd - ω``, solved exactly::

    ω' = ω_cmd + (ω - ω_cmd) e^{-dt/τ}
    """
    decay = math.exp(-dt / time_constant)
    return command + (speed - command) * decay


def rotor_wrench(
    thrust: np.ndarray, arm_length: float, kappa: float
) -> tuple[np.ndarray, np.ndarray]:
    """Collective thrust (N,) [N] and body torque (N, 3) [N m] from rotor thrusts (N, 4) [N]."""
    d = arm_length / math.sqrt(2.0)
    torque = np.zeros((thrust.shape[0], 3))
    collective = np.zeros(thrust.shape[0])
    for i in range(4):  # the rotors, not the envs
        t = thrust[:, i]
        collective += t
        torque[:, 0] += (d * ROTOR_Y[i]) * t
        torque[:, 1] -= (d * ROTOR_X[i]) * t
        torque[:, 2] -= (kappa * ROTOR_SPIN[i]) * t
    return collective, torque


def allocate(
    collective: np.ndarray,
    torque: np.ndarray,
    arm_length: float,
    kappa: float,
    max_thrust: float,
) -> np.ndarray:
    """Rotor thrusts (N, 4) in [0, max_thrust] [N] for a collective (N,) and torque (N, 3).

    Unsaturated it inverts :func:`rotor_wrench` exactly::

        T_i = T/4 + y_i τ_x / (4 d²) - x_i τ_y / (4 d²) - s_i τ_z / (4 κ)

    Yaw has the lowest priority: its share ``Y = -τ_z / (4 κ)`` (added as ``s_i Y``) is first
    limited to the room the collective and roll/pitch leave (no rotor leaves [0, max_thrust]
    because of yaw), then every thrust is clipped to its range.
    """
    d = arm_length / math.sqrt(2.0)
    base = (
        0.25 * collective[:, None]
        + (0.25 / d) * torque[:, 0:1] * ROTOR_Y
        - (0.25 / d) * torque[:, 1:2] * ROTOR_X
    )
    ccw, cw = ROTOR_SPIN > 0, ROTOR_SPIN < 0
    room_up, room_down = max_thrust - base, base
    room_pos = np.minimum(room_up[:, ccw].min(axis=1), room_down[:, cw].min(axis=1))
    room_neg = np.minimum(room_down[:, ccw].min(axis=1), room_up[:, cw].min(axis=1))
    yaw_share = np.clip(
        -0.25 / kappa * torque[:, 2], -np.maximum(room_neg, 0.0), np.maximum(room_pos, 0.0)
    )
    return np.clip(base + yaw_share[:, None] * ROTOR_SPIN, 0.0, max_thrust)
