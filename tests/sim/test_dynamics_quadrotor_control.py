"""Closed-loop behaviour of the quadrotor's cascaded PID, against the documented figures."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from uavspec.sim.dynamics.quadrotor import Quadrotor, QuadrotorConfig
from uavspec.sim.rotation import quat_to_euler
from uavspec.sim.types import State

DT = 0.02


def make(**overrides: Any) -> Quadrotor:
    return Quadrotor(QuadrotorConfig(**overrides))


def run(
    model: Quadrotor, action: np.ndarray, seconds: float, yaw: float = 0.0, wind: Any = None
) -> list[State]:
    n = action.shape[0]
    state = model.initial_state(np.tile([0.0, 0.0, 10.0], (n, 1)), np.full(n, yaw))
    air = np.zeros((n, 3)) if wind is None else np.broadcast_to(np.asarray(wind, float), (n, 3))
    out = []
    for _ in range(round(seconds / DT)):
        state = model.step(state, action, air, DT)
        out.append(state)
    return out


def settling_time(y: np.ndarray, final: float, band: float = 0.02) -> float:
    """First time after which ``y`` stays within ``band * |final|`` of ``final`` [s]."""
    outside = np.nonzero(np.abs(y - final) > band * abs(final))[0]
    assert len(outside) == 0 or outside[-1] < len(y) - 1, "never settles"
    return 0.0 if len(outside) == 0 else (outside[-1] + 2) * DT


@pytest.mark.parametrize(("command", "speed", "max_settle"), [(0.2, 1.0, 1.5), (1.0, 5.0, 2.0)])
def test_velocity_step_settles_without_overshoot(
    command: float, speed: float, max_settle: float
) -> None:
    traj = run(make(control="velocity"), np.array([[command, 0.0, 0.0, 0.0]]), 6.0)
    vx = np.array([s["velocity"][0, 0] for s in traj])
    assert settling_time(vx, speed) < max_settle
    assert vx.max() < 1.02 * speed
    final = traj[-1]
    np.testing.assert_allclose(final["velocity"], [[speed, 0, 0]], atol=2e-3 * speed)
    assert abs(final["position"][0, 2] - 10.0) < 0.05


def test_velocity_commands_are_in_the_heading_frame() -> None:
    # Heading 90° (facing +y): vx moves north, vy (left) moves west, vz climbs.
    traj = run(make(control="velocity"), np.array([[0.4, 0.2, 0.5, 0.0]]), 5.0, yaw=math.pi / 2)
    np.testing.assert_allclose(traj[-1]["velocity"], [[-1.0, 2.0, 1.0]], atol=0.01)


def test_velocity_horizontal_setpoint_norm_is_capped() -> None:
    traj = run(make(control="velocity"), np.array([[1.0, 1.0, 0.0, 0.0]]), 6.0)
    np.testing.assert_allclose(traj[-1]["velocity"], [[5 / math.sqrt(2)] * 2 + [0.0]], atol=0.02)


def test_velocity_mode_holds_still_in_constant_wind() -> None:
    # The integrator absorbs the unmodelled 4 m/s wind: the vehicle stops drifting.
    traj = run(make(control="velocity"), np.zeros((1, 4)), 10.0, wind=[4.0, -2.0, 0.0])
    np.testing.assert_allclose(traj[-1]["velocity"], np.zeros((1, 3)), atol=0.01)
    roll, pitch, _ = quat_to_euler(traj[-1]["quaternion"])[0]
    # Leaning into the wind: thrust towards -x (nose up, pitch < 0) and +y (left bank, roll < 0).
    assert pitch < -0.02 and roll < -0.01


@pytest.mark.parametrize("channel", [1, 2])
def test_attitude_step_settles(channel: int) -> None:
    # 20° roll (or pitch) step: within 2 % in < 0.6 s, overshoot < 2 %.
    action = np.zeros((1, 4))
    action[0, channel] = 20.0 / 30.0
    traj = run(make(control="attitude"), action, 2.0)
    angle = np.array([quat_to_euler(s["quaternion"])[0, channel - 1] for s in traj])
    target = math.radians(20.0)
    assert settling_time(angle, target) < 0.6
    assert angle.max() < 1.02 * target


def test_attitude_sign_convention() -> None:
    # Roll > 0 banks right (accelerates towards -y), pitch > 0 noses down (accelerates +x).
    roll = run(make(control="attitude"), np.array([[0.0, 0.5, 0.0, 0.0]]), 1.0)[-1]
    pitch = run(make(control="attitude"), np.array([[0.0, 0.0, 0.5, 0.0]]), 1.0)[-1]
    assert roll["velocity"][0, 1] < -1.0 and abs(roll["velocity"][0, 0]) < 1e-6
    assert pitch["velocity"][0, 0] > 1.0 and abs(pitch["velocity"][0, 1]) < 1e-6


@pytest.mark.parametrize(("tilt_deg", "max_sink"), [(10.0, 0.01), (25.0, 0.05)])
def test_neutral_throttle_holds_altitude_when_tilted(tilt_deg: float, max_sink: float) -> None:
    # Tilt compensation T = m g / (cos φ cos θ): once tilted, the vertical force is zero. Only the
    # motor lag during the tilt transient leaves a small sink rate (no altitude feedback here).
    model = make(control="attitude", drag_linear=(0, 0, 0), drag_quadratic=(0, 0, 0))
    traj = run(model, np.array([[0.0, tilt_deg / 30.0, tilt_deg / 30.0, 0.0]]), 3.0)
    vz = np.array([s["velocity"][0, 2] for s in traj])
    assert np.abs(vz).max() < max_sink
    np.testing.assert_allclose(vz[-50:], np.full(50, vz[-1]), atol=1e-4)  # no vertical force


def test_throttle_scales_hover_thrust() -> None:
    # Throttle +1, range 0.5: rotor speeds go from ω_h to r ω_h, r = sqrt(1.5), with lag τ, so
    # v_z(t) = g ∫ ((r + (1 - r) e^{-s/τ})² - 1) ds (no drag), up to the scheme's O(h) error
    # (thrust from the rotor speed at the end of each inner step of h).
    tau, t, r, h = 0.02, 1.0, math.sqrt(1.5), 0.001
    model = make(control="attitude", drag_linear=(0, 0, 0), drag_quadratic=(0, 0, 0), inner_dt=h)
    traj = run(model, np.array([[1.0, 0.0, 0.0, 0.0]]), t)
    integral = (
        (r * r - 1) * t
        + 2 * r * (1 - r) * tau * (1 - math.exp(-t / tau))
        + (1 - r) ** 2 * tau / 2 * (1 - math.exp(-2 * t / tau))
    )
    expected = [[0.0, 0.0, 9.81 * integral]]
    np.testing.assert_allclose(traj[-1]["velocity"], expected, atol=9.81 * (r * r - 1) * h)


@pytest.mark.parametrize("control", ["attitude", "velocity", "rates"])
def test_yaw_rate_tracking(control: str) -> None:
    # Heading rate u * 90 deg/s, within 2 % after 1.5 s.
    traj = run(make(control=control), np.array([[0.0, 0.0, 0.0, 0.8]]), 2.5)
    yaw = np.unwrap([quat_to_euler(s["quaternion"])[0, 2] for s in traj])
    rate = np.diff(yaw) / DT
    np.testing.assert_allclose(rate[75:], np.full(len(rate) - 75, math.radians(72.0)), rtol=0.02)


def test_body_rate_tracking() -> None:
    # rates mode: roll rate 0.2 * 180 deg/s tracked within 3 % after 0.25 s.
    traj = run(make(control="rates"), np.array([[0.0, 0.2, 0.0, 0.0]]), 0.5)
    p = np.array([s["angular_velocity"][0, 0] for s in traj])
    np.testing.assert_allclose(p[12:], np.full(len(p) - 12, math.radians(36.0)), rtol=0.03)


def test_motor_commands_map_to_rotor_speeds() -> None:
    model = make(control="motors", motor_time_constant=0.01)
    traj = run(model, np.array([[-1.0, 0.0, 0.5, 1.0]]), 0.3)
    np.testing.assert_allclose(traj[-1]["rotor_speed"], [[0.0, 500.0, 750.0, 1000.0]], atol=1e-9)
