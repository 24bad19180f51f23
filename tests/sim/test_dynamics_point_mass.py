"""Point mass against closed forms: free fall, terminal velocity, energy, velocity tracking."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from uavspec.sim import _jit
from uavspec.sim.dynamics.point_mass import GRAVITY, PointMass, PointMassConfig
from uavspec.sim.types import State

DT = 0.02


def make(**overrides: Any) -> PointMass:
    return PointMass(PointMassConfig(**overrides))


def run(model: PointMass, state: State, action: np.ndarray, steps: int) -> list[State]:
    wind = np.zeros((action.shape[0], 3))
    out = []
    for _ in range(steps):
        state = model.step(state, action, wind, DT)
        out.append(state)
    return out


def start(model: PointMass, z: float = 100.0) -> State:
    return model.initial_state(np.array([[0.0, 0.0, z]]), np.zeros(1))


def test_terminal_velocity_under_quadratic_drag() -> None:
    # m dv/dt = -m g + c v²  ->  v_t = sqrt(m g / c), a fixed point of the scheme as well.
    m, c = 1.5, 0.05
    model = make(control="acceleration", gravity_compensation=False, drag=c, mass=m)
    final = run(model, start(model, 5000.0), np.zeros((1, 4)), 2000)[-1]
    v_t = math.sqrt(m * GRAVITY / c)
    np.testing.assert_allclose(final["velocity"], [[0.0, 0.0, -v_t]], rtol=0, atol=1e-9)


def test_free_fall_loses_exactly_the_scheme_energy() -> None:
    # No drag, no thrust: semi-implicit Euler loses g² h² / 2 of specific energy per step and
    # never gains any; z_n = z0 - g h² n (n + 1) / 2.
    model = make(control="acceleration", gravity_compensation=False, drag=0.0)
    traj = run(model, start(model), np.zeros((1, 4)), 100)
    z = np.array([s["position"][0, 2] for s in traj])
    vz = np.array([s["velocity"][0, 2] for s in traj])
    n = np.arange(1, 101)
    np.testing.assert_allclose(z, 100.0 - GRAVITY * DT**2 * n * (n + 1) / 2, atol=1e-10)
    energy = np.concatenate([[GRAVITY * 100.0], 0.5 * vz**2 + GRAVITY * z])
    np.testing.assert_allclose(np.diff(energy), np.full(100, -0.5 * GRAVITY**2 * DT**2), atol=1e-9)


def test_kinetic_energy_decays_under_drag_and_is_kept_without() -> None:
    for drag in (0.0, 0.2):
        model = make(control="acceleration", drag=drag)
        state = start(model)
        state["velocity"] = np.array([[5.0, -3.0, 1.0]])
        traj = run(model, state, np.zeros((1, 4)), 200)
        kinetic = np.array([0.5 * (s["velocity"] ** 2).sum() for s in traj])
        if drag == 0.0:
            np.testing.assert_array_equal(kinetic, np.full(200, 0.5 * 35.0))
        else:
            assert np.all(np.diff(kinetic) < 0) and kinetic[-1] < 0.1 * kinetic[0]


def test_velocity_mode_tracks_setpoint_in_heading_frame() -> None:
    model = make(control="velocity", drag=0.0)
    state = model.initial_state(np.zeros((1, 3)), np.array([math.pi / 2]))
    final = run(model, state, np.array([[0.5, 0.0, -0.25, 0.0]]), 200)[-1]
    np.testing.assert_allclose(final["velocity"], [[0.0, 3.0, -1.5]], atol=1e-9)


def test_yaw_wraps_to_pi() -> None:
    model = make(max_yaw_rate_deg=90.0)
    final = run(model, start(model), np.array([[0.0, 0.0, 0.0, 1.0]]), 150)[-1]  # 270°
    np.testing.assert_allclose(final["yaw"], [-math.pi / 2], atol=1e-12)
    np.testing.assert_allclose(final["yaw_rate"], [math.pi / 2])


@pytest.mark.parametrize("control", ["acceleration", "velocity"])
@pytest.mark.parametrize("frame", ["heading", "world"])
@pytest.mark.parametrize("gravity_compensation", [True, False])
def test_kernel_path_bit_identical_to_numpy_steps(
    control: str, frame: str, gravity_compensation: bool
) -> None:
    # The numba step_path (all physics steps in one kernel call) against as many numpy step
    # calls: every state entry and the path, bit for bit, wind and yaw wrap included.
    rng = np.random.default_rng(7)
    n, steps = 257, 4
    model = make(control=control, frame=frame, gravity_compensation=gravity_compensation)
    state = model.initial_state(rng.uniform(-5, 5, (n, 3)), rng.uniform(-4, 4, n))
    state["velocity"] = rng.normal(0.0, 4.0, (n, 3))
    action = rng.uniform(-1, 1, (n, 4))
    action[:3] = 0.0  # a commanded stop: the velocity loop's norm at its smallest
    winds = rng.normal(0.0, 2.0, (steps, n, 3))
    expected = state
    path = np.empty((steps, n, 3))
    for k in range(steps):
        expected = model.step(expected, action, winds[k], DT)
        path[k] = expected["position"]
    with _jit.use_backend("numba"):
        got, got_path = model.step_path(state, action, winds, DT)
    assert sorted(got) == sorted(expected)
    for key, value in expected.items():
        np.testing.assert_array_equal(got[key], value, strict=True)
    np.testing.assert_array_equal(got_path, path, strict=True)


def test_kernel_body_matches_numpy_body() -> None:
    rng = np.random.default_rng(3)
    model = make()
    state = model.initial_state(rng.uniform(-5, 5, (301, 3)), rng.uniform(-7, 7, 301))
    state["yaw_rate"] = rng.normal(0.0, 1.0, 301)
    with _jit.use_backend("numpy"):
        expected = model.body(state)
    with _jit.use_backend("numba"):
        got = model.body(state)
    for field in ("position", "velocity", "attitude", "angular_velocity"):
        np.testing.assert_array_equal(getattr(got, field), getattr(expected, field), strict=True)
