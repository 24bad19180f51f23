"""Quadrotor physics against closed forms: hover, free fall, drag, energy, sub-stepping."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from uavspec.sim.dynamics import DYNAMICS
from uavspec.sim.dynamics.quadrotor import Quadrotor, QuadrotorConfig
from uavspec.sim.rotation import quat_from_euler, quat_to_euler
from uavspec.sim.types import State

DT = 0.02


def make(**overrides: Any) -> Quadrotor:
    return Quadrotor(QuadrotorConfig(**overrides))


def start(model: Quadrotor, n: int = 1, z: float = 10.0, yaw: float = 0.0) -> State:
    position = np.tile([0.0, 0.0, z], (n, 1))
    return model.initial_state(position, np.full(n, yaw))


def run(model: Quadrotor, state: State, action: np.ndarray, seconds: float) -> list[State]:
    wind = np.zeros((action.shape[0], 3))
    out = []
    for _ in range(round(seconds / DT)):
        state = model.step(state, action, wind, DT)
        out.append(state)
    return out


def test_registered_with_named_channels() -> None:
    assert DYNAMICS.get("quadrotor") is Quadrotor
    assert make().action_names == ("throttle", "roll", "pitch", "yaw_rate")
    assert make(control="velocity").action_names == ("vx", "vy", "vz", "yaw_rate")
    assert make(control="rates").action_names == ("throttle", "roll_rate", "pitch_rate", "yaw_rate")
    assert make(control="motors").action_names == ("motor_0", "motor_1", "motor_2", "motor_3")
    assert make(radius=0.4).collision_radius == 0.4


def test_config_rejects_a_vehicle_that_cannot_hover() -> None:
    with pytest.raises(ValidationError, match="max_rotor_speed must exceed the hover rotor speed"):
        QuadrotorConfig(mass=5.0, max_rotor_speed=600.0)
    with pytest.raises(ValidationError):
        QuadrotorConfig.model_validate({"bogus": 1.0})


def test_hover_thrust_equals_weight_at_the_initial_state() -> None:
    config = QuadrotorConfig(mass=1.3)
    np.testing.assert_allclose(config.hover_thrust, 1.3 * 9.81)
    np.testing.assert_allclose(config.hover_rotor_speed, math.sqrt(1.3 * 9.81 / 4e-5))
    state = start(Quadrotor(config), n=3, yaw=0.7)
    thrust = config.thrust_coefficient * state["rotor_speed"] ** 2
    np.testing.assert_allclose(thrust.sum(axis=1), np.full(3, 1.3 * 9.81), rtol=1e-14)
    np.testing.assert_allclose(quat_to_euler(state["quaternion"]), [[0, 0, 0.7]] * 3, atol=1e-15)


@pytest.mark.parametrize("control", ["attitude", "velocity", "rates"])
def test_neutral_action_holds_altitude_for_ten_seconds(control: str) -> None:
    model = make(control=control)
    state = start(model, yaw=1.0)
    final = run(model, state, np.zeros((1, 4)), 10.0)[-1]
    np.testing.assert_allclose(final["position"], [[0.0, 0.0, 10.0]], atol=0.02)
    np.testing.assert_allclose(final["velocity"], np.zeros((1, 3)), atol=1e-3)
    np.testing.assert_allclose(quat_to_euler(final["quaternion"]), [[0, 0, 1.0]], atol=1e-3)


def test_free_fall_with_rotors_off() -> None:
    # Semi-implicit Euler from rest: z_n = z0 - g h² n (n + 1) / 2 exactly, i.e. the closed form
    # z0 - g t² / 2 minus the integrator's g h t / 2.
    model = make(control="motors", drag_linear=(0, 0, 0), drag_quadratic=(0, 0, 0), inner_dt=0.005)
    state = start(model, z=100.0)
    state["rotor_speed"] = np.zeros((1, 4))
    traj = run(model, state, -np.ones((1, 4)), 2.0)
    z = np.array([s["position"][0, 2] for s in traj])
    n = np.arange(1, len(z) + 1) * 4  # inner steps: 0.02 s / 0.005 s
    h = 0.005
    np.testing.assert_allclose(z, 100.0 - 9.81 * h**2 * n * (n + 1) / 2, rtol=0, atol=1e-10)
    t = np.arange(1, len(z) + 1) * DT
    assert np.all(np.abs(z - (100.0 - 9.81 * t**2 / 2)) <= 9.81 * h * t / 2 + 1e-9)
    np.testing.assert_allclose(traj[-1]["rotor_speed"], np.zeros((1, 4)))


def test_terminal_velocity_under_vertical_drag() -> None:
    # Rotors off, linear + quadratic vertical drag: c_l v + c_q v² = m g at v_t.
    c_l, c_q, m = 0.15, 0.04, 1.0
    model = make(control="motors", drag_linear=(0.1, 0.1, c_l), drag_quadratic=(0, 0, c_q))
    state = start(model, z=1000.0)
    state["rotor_speed"] = np.zeros((1, 4))
    final = run(model, state, -np.ones((1, 4)), 20.0)[-1]
    v_t = (-c_l + math.sqrt(c_l**2 + 4 * c_q * m * 9.81)) / (2 * c_q)
    np.testing.assert_allclose(final["velocity"], [[0.0, 0.0, -v_t]], atol=1e-6)


def test_energy_decays_with_rotors_off_and_drag_on() -> None:
    # Tumbling and falling with no thrust: translational + rotational mechanical energy only falls.
    model = make(control="motors")
    state = start(model, z=50.0)
    state["rotor_speed"] = np.zeros((1, 4))
    state["velocity"] = np.array([[6.0, -3.0, 2.0]])
    state["angular_velocity"] = np.array([[4.0, -2.0, 3.0]])
    inertia = np.array(model.config.inertia)
    energies = []
    for s in run(model, state, -np.ones((1, 4)), 3.0):
        kinetic = (
            0.5 * (s["velocity"] ** 2).sum() + 0.5 * (inertia * s["angular_velocity"] ** 2).sum()
        )
        energies.append(kinetic + 9.81 * s["position"][0, 2])
    assert np.all(np.diff(energies) < 0)


def test_rotational_energy_is_conserved_without_drag_or_torque() -> None:
    # Torque-free asymmetric spin: |J ω| and ω·Jω stay put up to the O(h) integrator drift.
    model = make(control="motors", drag_rotational=(0, 0, 0), inertia=(0.007, 0.008, 0.013))
    state = start(model)
    state["rotor_speed"] = np.zeros((1, 4))
    state["angular_velocity"] = np.array([[1.0, 0.5, 2.0]])
    inertia = np.array(model.config.inertia)
    w0 = state["angular_velocity"]
    final = run(model, state, -np.ones((1, 4)), 1.0)[-1]["angular_velocity"]
    np.testing.assert_allclose((inertia * final**2).sum(), (inertia * w0**2).sum(), rtol=5e-3)
    momentum = np.linalg.norm(inertia * final)
    np.testing.assert_allclose(momentum, np.linalg.norm(inertia * w0), rtol=2e-3)


def test_step_is_inner_steps_of_inner_dt() -> None:
    model = make(control="attitude", inner_dt=0.005)
    action = np.array([[0.3, 0.2, -0.4, 0.5]])
    wind = np.array([[2.0, -1.0, 0.0]])
    once = model.step(start(model), action, wind, 0.02)
    four = start(model)
    for _ in range(4):
        four = model.step(four, action, wind, 0.005)
    for key in once:
        np.testing.assert_array_equal(once[key], four[key], err_msg=key)


def test_step_does_not_mutate_its_inputs() -> None:
    model = make(control="velocity")
    state = start(model, n=2)
    copy = {k: v.copy() for k, v in state.items()}
    action, wind = np.full((2, 4), 0.5), np.ones((2, 3))
    model.step(state, action, wind, DT)
    for key in state:
        np.testing.assert_array_equal(state[key], copy[key], err_msg=key)
    np.testing.assert_array_equal(action, np.full((2, 4), 0.5))


def test_large_dt_is_stable_and_attitude_stays_unit() -> None:
    model = make(control="attitude")
    rng = np.random.default_rng(5)
    state = start(model, n=16)
    for _ in range(50):
        state = model.step(state, rng.uniform(-1, 1, (16, 4)), np.zeros((16, 3)), 0.1)
    for value in state.values():
        assert np.all(np.isfinite(value))
    np.testing.assert_allclose(np.linalg.norm(state["quaternion"], axis=1), np.ones(16), atol=1e-12)
    assert np.all(np.abs(state["angular_velocity"]) < 20.0)


def test_body_view() -> None:
    model = make()
    state = start(model, n=2)
    state["quaternion"] = quat_from_euler(np.array([[0.1, 0.2, 0.3], [0.0, 0.0, -1.0]]))
    body = model.body(state)
    np.testing.assert_array_equal(body.position, state["position"])
    np.testing.assert_array_equal(body.attitude, state["quaternion"])
    np.testing.assert_array_equal(body.angular_velocity, state["angular_velocity"])
