"""Quadrotor building blocks: mixer, motor lag, rigid body, controller pieces."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim.dynamics._pid import (
    QuadrotorGains,
    pi_step,
    rate_loop,
    thrust_direction,
    tilt_rate_setpoint,
    velocity_reference,
    yaw_rate_feedforward,
)
from uavspec.sim.dynamics._rigid_body import RigidBody, rigid_body_step
from uavspec.sim.dynamics._rotors import allocate, motor_lag, rotor_wrench
from uavspec.sim.rotation import quat_from_euler, quat_from_yaw, quat_to_matrix

ARM, KAPPA, T_MAX = 0.25, 0.016, 10.0


def test_allocation_inverts_the_wrench() -> None:
    rng = np.random.default_rng(0)
    collective = rng.uniform(8.0, 12.0, 50)
    torque = rng.uniform(-0.2, 0.2, (50, 3)) * [1.0, 1.0, 0.1]
    thrust = allocate(collective, torque, ARM, KAPPA, T_MAX)
    assert np.all((thrust > 0) & (thrust < T_MAX))
    got_collective, got_torque = rotor_wrench(thrust, ARM, KAPPA)
    np.testing.assert_allclose(got_collective, collective, rtol=1e-13)
    np.testing.assert_allclose(got_torque, torque, atol=1e-13)


def test_rotor_layout_signs() -> None:
    # Rotor order: front right, rear left, front left, rear right (FLU body frame).
    d = ARM / math.sqrt(2)
    thrust = np.eye(4)  # 1 N on one rotor at a time
    collective, torque = rotor_wrench(thrust, ARM, KAPPA)
    np.testing.assert_allclose(collective, np.ones(4))
    expected = np.array(
        [
            [-d, -d, -KAPPA],  # front right (y < 0: τx < 0; x > 0: τy < 0), counter-clockwise
            [d, d, -KAPPA],  # rear left, counter-clockwise like front right
            [d, -d, KAPPA],  # front left, clockwise
            [-d, d, KAPPA],  # rear right
        ]
    )
    np.testing.assert_allclose(torque, expected, atol=1e-15)


def test_yaw_has_lowest_priority_under_saturation() -> None:
    # Hover thrust with a huge yaw demand: collective and roll/pitch survive, yaw is limited.
    collective = np.array([9.81])
    torque = np.array([[0.1, -0.05, 5.0]])
    thrust = allocate(collective, torque, ARM, KAPPA, T_MAX)
    got_collective, got_torque = rotor_wrench(thrust, ARM, KAPPA)
    np.testing.assert_allclose(got_collective, collective, rtol=1e-13)
    np.testing.assert_allclose(got_torque[:, :2], torque[:, :2], atol=1e-13)
    assert 0.0 < got_torque[0, 2] < 5.0
    assert thrust.min() == 0.0 or thrust.max() == T_MAX


def test_motor_lag_is_the_exact_exponential() -> None:
    speed = np.zeros((1, 4))
    command = np.full((1, 4), 800.0)
    for _ in range(10):
        speed = motor_lag(speed, command, 0.02, 0.002)
    np.testing.assert_allclose(speed, 800.0 * (1 - math.exp(-1.0)) * np.ones((1, 4)), rtol=1e-13)


def test_rigid_body_constant_torque_and_force() -> None:
    # From rest: ω_n = n h τ/J exactly; v_n = n h F/m; p_n = h² F/m n(n+1)/2 (semi-implicit).
    inertia = np.array([0.01, 0.02, 0.03])
    body = RigidBody(
        np.zeros((1, 3)), np.zeros((1, 3)), quat_from_yaw(np.zeros(1)), np.zeros((1, 3))
    )
    force, torque = np.array([[2.0, 0.0, -1.0]]), np.array([[0.0, 0.0, 0.003]])
    h, n = 0.01, 100
    for _ in range(n):
        body, alpha = rigid_body_step(body, force, torque, 0.5, inertia, h)
    np.testing.assert_allclose(alpha, [[0.0, 0.0, 0.1]], atol=1e-15)
    np.testing.assert_allclose(body.angular_velocity, [[0.0, 0.0, 0.1]], atol=1e-14)
    np.testing.assert_allclose(body.velocity, [[4.0, 0.0, -2.0]], atol=1e-13)
    np.testing.assert_allclose(body.position, [[2.02, 0.0, -1.01]], atol=1e-13)
    yaw = 0.5 * 0.1 * h * (n + 1)  # Σ ω_k h = τ/J h² n(n+1)/2
    np.testing.assert_allclose(body.quaternion, quat_from_yaw(np.array([yaw])), atol=1e-14)


def test_torque_free_spin_about_a_principal_axis_is_steady() -> None:
    inertia = np.array([0.01, 0.02, 0.03])
    omega = np.array([[0.0, 3.0, 0.0]])
    body = RigidBody(np.zeros((1, 3)), np.zeros((1, 3)), quat_from_yaw(np.zeros(1)), omega)
    for _ in range(200):
        body, _ = rigid_body_step(body, np.zeros((1, 3)), np.zeros((1, 3)), 1.0, inertia, 0.005)
    np.testing.assert_array_equal(body.angular_velocity, omega)


def test_pi_step_clamps_the_integral() -> None:
    out, integral = pi_step(
        np.array([[1.0, -1.0, 0.0]]), np.zeros((1, 3)), np.full(3, 2.0), np.full(3, 50.0), 0.3, 0.01
    )
    np.testing.assert_allclose(integral, [[0.3, -0.3, 0.0]])
    np.testing.assert_allclose(out, [[2.3, -2.3, 0.0]])


def test_velocity_reference_rate_limit_and_landing() -> None:
    ref = np.zeros((2, 3))
    setpoint = np.array([[10.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    ref, accel = velocity_reference(ref, setpoint, 0.5, 4.0, 0.01)
    np.testing.assert_allclose(accel, [[4.0, 0, 0], [0.2, 0, 0]])
    np.testing.assert_allclose(ref, [[0.04, 0, 0], [0.002, 0, 0]])
    raw, zero = velocity_reference(ref, setpoint, 0.0, 4.0, 0.01)
    np.testing.assert_array_equal(raw, setpoint)
    np.testing.assert_array_equal(zero, np.zeros((2, 3)))


def test_thrust_direction_respects_tilt_limit() -> None:
    accel = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 0.0, -50.0]])
    f, z = thrust_direction(accel, 9.81, math.radians(30))
    np.testing.assert_allclose(f[0], [0, 0, 9.81])
    np.testing.assert_allclose(f[1], [9.81 * math.tan(math.radians(30)), 0, 9.81])
    np.testing.assert_allclose(f[2], [0, 0, 0.981])
    np.testing.assert_allclose(np.linalg.norm(z, axis=1), np.ones(3))
    np.testing.assert_allclose(z[1], [0.5, 0, math.sqrt(3) / 2], atol=1e-15)


def test_tilt_error_is_the_rotation_vector() -> None:
    # Level body, desired axis tilted 0.3 rad towards +x: rotate about body +y by 0.3 rad.
    rotation = quat_to_matrix(quat_from_yaw(np.zeros(2)))
    z_desired = np.array([[math.sin(0.3), 0.0, math.cos(0.3)], [0.0, 0.0, 1.0]])
    rates = tilt_rate_setpoint(rotation, z_desired, 6.0)
    np.testing.assert_allclose(rates, [[0.0, 1.8, 0.0], [0.0, 0.0, 0.0]], atol=1e-14)


def test_yaw_feedforward_is_world_z_in_body() -> None:
    q = quat_from_euler(np.array([[0.2, -0.1, 1.0]]))
    rotation = quat_to_matrix(q)
    rates = yaw_rate_feedforward(rotation, np.array([2.0]))
    np.testing.assert_allclose(
        rates, 2.0 * rotation.transpose(0, 2, 1) @ [0.0, 0.0, 1.0], atol=1e-15
    )
    roll, pitch = 0.2, -0.1  # p = -sinθ ψ̇, q = sinφ cosθ ψ̇, r = cosφ cosθ ψ̇
    expected = 2.0 * np.array(
        [-math.sin(pitch), math.sin(roll) * math.cos(pitch), math.cos(roll) * math.cos(pitch)]
    )
    np.testing.assert_allclose(rates[0], expected, atol=1e-14)


def test_rate_loop_pid_terms() -> None:
    gains = QuadrotorGains(rate_p_xy=20, rate_i_xy=10, rate_d_xy=0.05, rate_p_z=6, rate_i_z=0.5)
    alpha, integral = rate_loop(
        rate_sp=np.array([[1.0, 0.0, 2.0]]),
        omega=np.array([[0.5, 0.1, 0.0]]),
        angular_accel=np.array([[10.0, -4.0, 3.0]]),
        integral=np.array([[0.2, 0.0, 0.0]]),
        gains=gains,
        h=0.01,
    )
    # I' = I + k_i e h;  α = k_p e + I' - k_d ω̇ (no D on yaw).
    np.testing.assert_allclose(integral, [[0.25, -0.01, 0.01]], atol=1e-15)
    np.testing.assert_allclose(alpha, [[10.25 - 0.5, -2.01 + 0.2, 12.01]], atol=1e-13)
