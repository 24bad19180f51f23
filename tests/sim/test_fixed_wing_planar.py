"""The planar fixed-wing model: turns against the closed form, the speed response, the heading
and goal autopilots, batching, altitude hold, and a two-aircraft game end to end."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test
from pydantic import ValidationError

from uavspec.envs.game import BatchedGame
from uavspec.envs.parallel import UavParallelEnv
from uavspec.sim.dynamics import DYNAMICS
from uavspec.sim.dynamics.fixed_wing_planar import (
    FixedWingPlanar,
    FixedWingPlanarConfig,
    wrap_angle,
)
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

G = 9.81
A_SOUND = 340.0


def model(**options: object) -> FixedWingPlanar:
    return FixedWingPlanar(FixedWingPlanarConfig(**options))  # type: ignore[arg-type]


def speed_action(mach: float, low: float = 0.4, high: float = 1.2) -> float:
    """The speed channel's value that commands ``mach``."""
    return 2.0 * (mach - low) / (high - low) - 1.0


def fly(
    m: FixedWingPlanar, state: dict[str, np.ndarray], action: np.ndarray, steps: int, dt: float
) -> tuple[dict[str, np.ndarray], list[dict[str, np.ndarray]]]:
    wind = np.zeros((action.shape[0], 3))
    out = []
    for _ in range(steps):
        state = m.step(state, action, wind, dt)
        out.append(state)
    return state, out


def measured_load_factor(
    start: dict[str, np.ndarray], path: list[dict[str, np.ndarray]], dt: float
) -> np.ndarray:
    """(steps, N) load factors measured from the heading change of each step and the mean
    of the speeds before and after it: sqrt(1 + (omega v / g)^2)."""
    yaws = np.array([start["yaw"], *[s["yaw"] for s in path]])
    speeds = np.array([start["speed"], *[s["speed"] for s in path]])
    omega = wrap_angle(np.diff(yaws, axis=0)) / dt
    v = 0.5 * (speeds[1:] + speeds[:-1])
    return np.sqrt(1 + (omega * v / G) ** 2)


def fit_circle(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares circle (Kåsa): x^2 + y^2 = 2 a x + 2 b y + c."""
    x, y = xy[:, 0], xy[:, 1]
    design = np.stack([2 * x, 2 * y, np.ones_like(x)], axis=1)
    (a, b, c), *_ = np.linalg.lstsq(design, x * x + y * y, rcond=None)
    return np.array([a, b]), float(np.sqrt(c + a * a + b * b))


def test_registered_with_its_channels() -> None:
    assert DYNAMICS.get("fixed_wing_planar") is FixedWingPlanar
    assert model().action_names == ("turn", "speed")
    assert model(control="heading").action_names == ("heading", "speed")
    assert model(control="goal").action_names == ("goal_x", "goal_y", "speed")
    assert model().collision_radius == 10.0
    with pytest.raises(ValidationError):
        FixedWingPlanarConfig(n_min=5.0, n_max=4.0)
    with pytest.raises(ValidationError):
        FixedWingPlanarConfig(mach_min=1.0, mach_max=0.8)


@pytest.mark.parametrize(("mach", "n", "a"), [(0.8, 4.0, 1.0), (0.6, 2.5, -0.5), (1.1, 3.0, 2 / 3)])
def test_turn_is_the_closed_form_circle(mach: float, n: float, a: float) -> None:
    """At constant speed and load factor: radius v^2 / (g sqrt(n^2 - 1)), period 2 pi v / omega."""
    m = model(initial_mach=mach)
    v = mach * A_SOUND
    state = m.initial_state(np.array([[1000.0, -2000.0, 5000.0]]), np.array([0.3]))
    action = np.array([[a, speed_action(mach)]])
    omega = G * np.sqrt(n * n - 1) / v
    dt = 0.05
    period = 2 * np.pi / omega
    steps = int(period // dt)
    final, path = fly(m, state, action, steps, dt)
    xy = np.array([s["position"][0, :2] for s in path])
    centre, radius = fit_circle(xy)
    want = v * v / (G * np.sqrt(n * n - 1))
    np.testing.assert_allclose(radius, want, rtol=1e-9)
    distances = np.linalg.norm(xy - centre, axis=1)
    np.testing.assert_allclose(distances, want, rtol=1e-9)
    np.testing.assert_allclose(path[-1]["yaw_rate"], np.sign(a) * omega, rtol=1e-12)
    np.testing.assert_allclose(path[-1]["load_factor"], n, rtol=1e-12)
    # the turn's sign: a > 0 turns left (counter-clockwise), the centre on the left
    heading = np.array([np.cos(0.3), np.sin(0.3)])
    to_centre = centre - np.array([1000.0, -2000.0])
    assert np.sign(heading[0] * to_centre[1] - heading[1] * to_centre[0]) == np.sign(a)
    # a full circle: back to the start (heading and position) after 2 pi / omega
    rest = period - steps * dt
    final = m.step(final, action, np.zeros((1, 3)), rest)
    np.testing.assert_allclose(final["position"][0, :2], [1000.0, -2000.0], atol=1e-6)
    assert abs(wrap_angle(final["yaw"] - 0.3)[0]) < 1e-9
    np.testing.assert_allclose(final["speed"], v, rtol=1e-14)


def test_turn_channel_maps_to_the_load_factor_band() -> None:
    m = model(n_min=2.0, n_max=4.0)
    state = m.initial_state(np.zeros((5, 3)), np.zeros(5))
    turn = np.array([-1.0, -0.5, 0.0, 0.25, 1.0])
    action = np.stack([turn, np.full(5, speed_action(0.8))], axis=1)
    new = m.step(state, action, np.zeros((5, 3)), 0.1)
    np.testing.assert_allclose(new["load_factor"], [4.0, 3.0, 1.0, 2.5, 4.0], rtol=1e-12)
    assert list(np.sign(new["yaw_rate"])) == [-1.0, -1.0, 0.0, 1.0, 1.0]
    # n_min = 1: a = 0 flies straight, small commands turn gently
    straight = model()
    new = straight.step(state, action, np.zeros((5, 3)), 0.1)
    np.testing.assert_allclose(new["load_factor"], [4.0, 2.5, 1.0, 1.75, 4.0], rtol=1e-12)
    np.testing.assert_allclose(new["position"][2], [0.1 * 0.8 * A_SOUND, 0.0, 0.0], rtol=1e-12)


def test_straight_flight_is_the_limit_of_the_arc() -> None:
    m = model()
    state = m.initial_state(np.array([[0.0, 0.0, 100.0]]), np.array([1.0]))
    tiny = np.array([[1e-12, speed_action(0.8)]])  # n - 1 ~ 3e-12: theta ~ 1e-7 rad
    new = m.step(state, tiny, np.zeros((1, 3)), 0.1)
    want = 0.1 * 0.8 * A_SOUND * np.array([np.cos(1.0), np.sin(1.0)])
    np.testing.assert_allclose(new["position"][0, :2], want, rtol=1e-6)
    assert np.all(np.isfinite(new["position"]))


def test_speed_is_a_first_order_response_clipped_to_the_mach_bounds() -> None:
    tau = 10.0
    m = model(speed_time_constant=tau)
    state = m.initial_state(np.zeros((4, 3)), np.zeros(4))
    v0 = 0.8 * A_SOUND
    action = np.array([[0.0, 1.0], [0.0, -1.0], [0.0, 5.0], [0.0, -7.0]])  # the last two clip
    dt, steps = 0.1, 300
    _, path = fly(m, state, action, steps, dt)
    t = dt * np.arange(1, steps + 1)
    speeds = np.array([s["speed"] for s in path])
    for row, target in enumerate([1.2, 0.4, 1.2, 0.4]):
        want = target * A_SOUND + (v0 - target * A_SOUND) * np.exp(-t / tau)
        np.testing.assert_allclose(speeds[:, row], want, rtol=1e-12)
    assert speeds.max() <= 1.2 * A_SOUND and speeds.min() >= 0.4 * A_SOUND
    # the distance flown straight is the integral of the speed
    flown = path[-1]["position"][:, 0]
    v_cmd = np.array([1.2, 0.4, 1.2, 0.4]) * A_SOUND
    want = v_cmd * t[-1] + (v0 - v_cmd) * tau * (1 - np.exp(-t[-1] / tau))
    np.testing.assert_allclose(flown, want, rtol=1e-10)
    np.testing.assert_allclose(
        np.linalg.norm(path[-1]["velocity"], axis=1), path[-1]["speed"], rtol=1e-12
    )


@pytest.mark.parametrize(
    ("start", "command", "direction"), [(0.0, 0.5, 1.0), (0.0, -0.5, -1.0), (2.8, -0.9, 1.0)]
)
def test_heading_mode_turns_the_short_way_and_settles(
    start: float, command: float, direction: float
) -> None:
    """(2.8 rad to -0.9 pi: the short way is left, through pi.)"""
    m = model(control="heading", n_max=4.0)
    state = m.initial_state(np.array([[0.0, 0.0, 3000.0]]), np.array([start]))
    action = np.array([[command, speed_action(0.8)]])
    _, path = fly(m, state, action, 600, 0.1)
    rates = np.array([s["yaw_rate"][0] for s in path])
    assert np.sign(rates[0]) == direction
    assert np.all(rates * direction >= 0)  # one way only: no overshoot, no reversal
    n = measured_load_factor(state, path, 0.1)
    assert n.max() <= 4.0 * (1 + 1e-9)
    assert n.max() > 3.9  # a big heading error turns at the limit
    errors = [abs(wrap_angle(np.array([s["yaw"][0] - command * np.pi]))[0]) for s in path]
    assert errors[-1] < 1e-9 and max(np.diff(errors)) <= 1e-12  # monotone, settled
    assert abs(rates[-1]) < 1e-9


def test_goal_mode_reaches_the_goal_point() -> None:
    scale = 30000.0
    m = model(control="goal", goal_scale=scale, n_max=4.0)
    starts = np.array([[0.0, 0.0, 5000.0], [-20000.0, 10000.0, 6000.0], [5000.0, 5000.0, 7000.0]])
    yaws = np.array([np.pi, 0.0, -2.0])
    goals = np.array([[0.5, 0.2], [0.1, -0.6], [-0.3, 0.4]])
    state = m.initial_state(starts, yaws)
    action = np.concatenate([goals, np.full((3, 1), speed_action(1.0))], axis=1)
    _, path = fly(m, state, action, 1500, 0.1)
    xy = np.array([s["position"][:, :2] for s in path])
    closest = np.linalg.norm(xy - goals * scale, axis=2).min(axis=0)
    assert np.all(closest < 0.1 * 1.0 * A_SOUND)  # within one step's flight
    n = measured_load_factor(state, path, 0.1)  # accelerating: v_bar, the trapezoid's ~1e-6
    assert n.max() <= 4.0 * (1 + 1e-5) and n.max() > 3.9
    np.testing.assert_allclose(n, np.array([s["load_factor"] for s in path]), rtol=1e-5)
    np.testing.assert_array_equal(xy.shape, (1500, 3, 2))


@pytest.mark.parametrize("control", ["turn", "heading", "goal"])
def test_batched_equals_row_by_row_and_altitude_is_held(control: str) -> None:
    m = model(control=control, n_min=1.5, goal_scale=20000.0)
    rng = np.random.default_rng(4)
    n = 16
    position = np.concatenate(
        [rng.uniform(-20000, 20000, (n, 2)), rng.uniform(1000, 9000, (n, 1))], axis=1
    )
    state = m.initial_state(position, rng.uniform(-np.pi, np.pi, n))
    singles = [{k: v[i : i + 1] for k, v in state.items()} for i in range(n)]
    wind = np.zeros((n, 3))
    for _ in range(40):
        action = rng.uniform(-1, 1, (n, len(m.action_names)))
        winds = rng.normal(0, 5, (3, n, 3))
        state, path = m.step_path(state, action, winds, 0.1)
        singles_next = []
        for i, s in enumerate(singles):
            s, p = m.step_path(s, action[i : i + 1], winds[:, i : i + 1], 0.1)
            np.testing.assert_array_equal(path[:, i : i + 1], p)
            singles_next.append(s)
        singles = singles_next
        np.testing.assert_array_equal(state["position"][:, 2], position[:, 2])
        np.testing.assert_array_equal(path[:, :, 2], np.broadcast_to(position[:, 2], (3, n)))
    for key, value in state.items():
        np.testing.assert_array_equal(value, np.concatenate([s[key] for s in singles]), key)
    body = m.body(state)
    np.testing.assert_array_equal(body.velocity[:, 2], 0.0)
    np.testing.assert_allclose(np.linalg.norm(body.velocity, axis=1), state["speed"])
    np.testing.assert_array_equal(body.angular_velocity[:, :2], 0.0)
    np.testing.assert_array_equal(body.angular_velocity[:, 2], state["yaw_rate"])
    # the step is the same with and without wind (the model ignores it)
    again = m.step(state, action, wind, 0.1)
    windy = m.step(state, action, rng.normal(0, 5, (n, 3)), 0.1)
    for key in again:
        np.testing.assert_array_equal(again[key], windy[key])


GAME = """\
name: two_aircraft
seed: 2
scenario:
  world: {shape: box, x: [-30000, 30000], y: [-30000, 30000], ceiling: 20000}
  target: {spawn: {kind: fixed, position: [15000, 15000, 5000]}, radius: 1000}
  physics: {dt: 0.1, action_repeat: 10}
  agents:
    - name: strike
      team: blue
      dynamics: {kind: fixed_wing_planar, control: turn, n_min: 2.0, n_max: 4.0}
      spawn: {kind: uniform_box, low: [-20000, -20000, 5000], high: [-15000, -15000, 5000]}
      yaw_deg: [0, 90]
      sensors:
        - {kind: relative, name: to_escort, other: escort, quantities: [position, velocity],
           frame: heading, position_scale: 10000, velocity_scale: 340}
    - name: escort
      team: blue
      dynamics: {kind: fixed_wing_planar, control: goal, goal_scale: 30000}
      spawn: {kind: uniform_box, low: [-25000, -25000, 5000], high: [-20000, -20000, 5000]}
      yaw_deg: [0, 90]
      sensors:
        - {kind: relative, name: to_strike, other: strike, quantities: [position, velocity],
           frame: heading, position_scale: 10000, velocity_scale: 340}
sensors:
  - {kind: relative, name: to_target, other: target, quantities: [position], position_scale: 10000}
  - {kind: position}
  - {kind: velocity_world, velocity_scale: 340}
  - {kind: imu}
rewards:
  terms:
    - {kind: time_penalty, weight: 1.0}
    - {kind: ground_collision, weight: 5.0}
termination: {max_steps: 30}
outcomes:
  - {kind: proximity, name: strike_in, between: [strike, target], within: 10000, winner: blue}
  - {kind: time_limit, winner: blue}
"""


def game_spec(tmp_path: Path) -> Spec:
    path = tmp_path / "two_aircraft.yaml"
    path.write_text(GAME)
    return load_spec(path, several_agents=True)


def test_two_aircraft_play_a_batched_game(tmp_path: Path) -> None:
    spec = game_spec(tmp_path)
    n = 4
    game = BatchedGame(spec, n, seed=1)
    obs = game.reset()
    assert set(obs) == {"strike", "escort"}
    start = game.positions()
    rng = np.random.default_rng(0)
    events = []
    for _ in range(20):
        actions = {
            "strike": rng.uniform(-1, 1, (n, 2)),
            "escort": np.tile([0.5, 0.5, 1.0], (n, 1)),
        }
        obs, reward, terminated, truncated, infos = game.step(actions)
        for name in obs:
            assert np.all(np.isfinite(obs[name])) and np.all(np.isfinite(reward[name]))
            events += list(infos[name]["event"])
        positions = game.positions()
        live = ~(terminated["strike"] | truncated["strike"])
        if live.any():
            np.testing.assert_array_equal(positions["strike"][live, 2], 5000.0)
        if (terminated["strike"] | truncated["strike"]).any():
            break
    assert "crash_ground" not in events and "crash_ceiling" not in events
    moved = np.linalg.norm(game.positions()["escort"] - start["escort"], axis=1)
    assert np.all(moved > 1000.0)  # ~ 270 m/s for 20 s and more


def test_two_aircraft_pass_the_parallel_api_test(tmp_path: Path) -> None:
    spec = game_spec(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(UavParallelEnv(spec), num_cycles=100)
