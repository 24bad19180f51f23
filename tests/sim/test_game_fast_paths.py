"""The cheaper paths of a game step give the numbers of the plain ones: the compiled first-event
search, Euclidean proximity and closing speed against their numpy references, the reset rows'
bodies, a reset's frames, the uniform spawn draws, row takes and a reward of one objective."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.rewards._compose import RewardFunction
from uavspec.rewards.closing_speed import ClosingSpeed, ClosingSpeedConfig
from uavspec.sim import _jit
from uavspec.sim.dynamics._point_mass_kernel import point_mass_attitude, point_mass_attitude_rows
from uavspec.sim.dynamics.point_mass import PointMass, PointMassConfig
from uavspec.sim.events import detect_events
from uavspec.sim.outcomes import Bodies, Proximity, ProximityConfig
from uavspec.sim.spawn import uniform
from uavspec.sim.types import BodyState, Frame, ObstacleArrays, SceneInfo, Transition, take_rows
from uavspec.spec.task import Rewards, Termination

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")


def _scene(shape: str) -> SceneInfo:
    return SceneInfo(
        world_shape=shape, world_x=(-5.0, 5.0), world_y=(-4.0, 4.0), world_center=(0.5, 0.0),
        world_radius=4.5, ground=0.0, ceiling=6.0, target_radius=1.0, trigger_margin=0.5,
        collision_radius=0.3, action_names=("vx", "vy", "vz", "yaw_rate"), control_period=0.1,
        max_steps=50,
    )  # fmt: skip


def _frame(position: np.ndarray, target: np.ndarray, steps: np.ndarray) -> Frame:
    n = position.shape[0]
    body = BodyState(position, np.zeros((n, 3)), np.tile([1.0, 0, 0, 0], (n, 1)), np.zeros((n, 3)))
    return Frame(body, target, ObstacleArrays.empty(n), np.zeros((n, 4)), steps)


@pytest.mark.parametrize("shape", ["box", "cylinder", "planar"])
@pytest.mark.parametrize("segments", [1, 2, 3])
def test_first_events_kernel_gives_the_numpy_reference_events(shape: str, segments: int) -> None:
    rng = np.random.default_rng(segments)
    n = 3000
    path = rng.uniform([-6, -5, -0.5], [6, 5, 7], (segments + 1, n, 3))  # some leave, some land
    target = rng.uniform([-5, -4, 0], [5, 4, 6], (n, 3))
    target[::7] = path[1, ::7]  # exact hits on a segment's end
    steps = rng.integers(45, 55, n)
    frame = _frame(path[-1], target, steps)
    for termination in (Termination(max_steps=50), Termination(max_steps=50, out_of_bounds=False,
                        crash_ground=False, target_success=False)):  # fmt: skip
        events = []
        for backend in _jit.BACKENDS:
            with _jit.use_backend(backend):
                events.append(detect_events(frame, _scene(shape), termination, path))
        fast, ref = events
        for name in ("success", "crash_ground", "crash_obstacle", "out_of_bounds", "timeout",
                     "obstacle_trigger"):  # fmt: skip
            np.testing.assert_array_equal(getattr(fast, name), getattr(ref, name), err_msg=name)
        assert fast.terminated.any() or not termination.out_of_bounds


def _proximity_both(bodies: Bodies, within: float) -> list[np.ndarray]:
    outcome = Proximity(ProximityConfig(between=("a", "b"), within=within, winner="x"))
    out = []
    for backend in _jit.BACKENDS:
        with _jit.use_backend(backend):
            out.append(outcome.holds(bodies))
    return out


@pytest.mark.parametrize("rest", [None, "a", "b", "both"])
def test_euclidean_proximity_kernel_gives_the_numpy_reference(rest: str | None) -> None:
    rng = np.random.default_rng(4)
    n, points = 2000, 3
    paths = {k: rng.uniform(-2, 2, (points, n, 3)) for k in ("a", "b")}
    for k in ("a", "b"):
        if rest in (k, "both"):
            paths[k] = paths[k][:1]  # a body at rest (the target): one point
    paths["a"][0, ::11] = np.nan  # a nan distance is never within
    b = Bodies(paths, {k: np.ones(n, bool) for k in paths}, np.zeros(n, np.int64), 0.0, 10)
    fast, ref = _proximity_both(b, 1.5)
    assert fast.dtype == ref.dtype == bool
    np.testing.assert_array_equal(fast, ref)
    assert 0 < fast.sum() < n
    start_only = dict(paths, a=np.repeat(paths["b"][:1], points, axis=0))  # met at the start
    b = Bodies(start_only, b.alive, b.step, 0.0, 10)
    fast, ref = _proximity_both(b, 1e-9)
    np.testing.assert_array_equal(fast, ref)


def test_closing_speed_kernel_gives_the_numpy_reference() -> None:
    rng = np.random.default_rng(6)
    n = 2000
    scene = _scene("box")

    def frame(scale: float) -> Frame:
        f = _frame(rng.normal(0, scale, (n, 3)), rng.normal(0, 5, (n, 3)), np.zeros(n, np.int64))
        other = BodyState(rng.normal(0, 5, (n, 3)), f.body.velocity, f.body.attitude,
                          f.body.angular_velocity)  # fmt: skip
        return Frame(f.body, f.target, f.obstacles, f.action, f.step, {"e": other, "p": f.body})

    before, after = frame(5.0), frame(5.0)
    before.body.position[::13] = np.nan
    events = detect_events(after, scene, Termination(max_steps=50))
    transition = Transition(before, after, events, 0.1, 50)
    for other in ("e", "target"):
        term = ClosingSpeed(ClosingSpeedConfig(other=other, max_speed=3.0), scene)
        out = []
        for backend in _jit.BACKENDS:
            with _jit.use_backend(backend):
                out.append(term(transition))
        np.testing.assert_array_equal(out[0], out[1])
        assert np.isnan(out[0][::13]).all() and (np.abs(out[0]) == 1.0).any()


def test_the_attitude_of_some_rows_is_that_of_every_row() -> None:
    rng = np.random.default_rng(8)
    n = 300
    yaw, rate = rng.uniform(-4, 4, n), rng.normal(0, 1, n)
    old_q, old_w = point_mass_attitude(rng.uniform(-4, 4, n), rng.normal(0, 1, n))
    rows = np.sort(rng.choice(n, 40, replace=False))
    q, w = point_mass_attitude_rows(yaw, rate, old_q, old_w, rows)
    full_q, full_w = point_mass_attitude(yaw, rate)
    np.testing.assert_array_equal(q[rows], full_q[rows])
    np.testing.assert_array_equal(w[rows], full_w[rows])
    keep = np.setdiff1d(np.arange(n), rows)
    np.testing.assert_array_equal(q[keep], old_q[keep])
    np.testing.assert_array_equal(w[keep], old_w[keep])
    model = PointMass(PointMassConfig())
    state = model.initial_state(rng.normal(0, 3, (n, 3)), yaw)
    state["yaw_rate"] = rate
    previous = model.body(model.initial_state(rng.normal(0, 3, (n, 3)), rng.uniform(-4, 4, n)))
    for backend in _jit.BACKENDS:
        with _jit.use_backend(backend):
            body, full = model.body_rows(state, previous, rows), model.body(state)
        np.testing.assert_array_equal(body.attitude[rows], full.attitude[rows])
        np.testing.assert_array_equal(body.position, full.position)


def test_uniform_draws_rng_uniforms_numbers() -> None:
    low, high = np.array([-15.0, -15.0, 3.0]), np.array([-10.0, 15.0, 3.0])  # a flat side too
    for n in (0, 1, 5, 1000):
        a, b = np.random.default_rng(n), np.random.default_rng(n)
        np.testing.assert_array_equal(uniform(a, low, high, n), b.uniform(low, high, (n, 3)))
        assert a.random() == b.random()  # the generators advanced alike


def test_take_rows_is_indexing() -> None:
    x = np.arange(60.0).reshape(10, 2, 3)
    for rows in (np.array([3, 0, 9, 3]), np.array([], dtype=np.int64), np.arange(10) % 3 == 0,
                 np.array([-1, 2])):  # fmt: skip
        got = take_rows(x, rows)
        np.testing.assert_array_equal(got, x[rows])
        assert got.shape == x[rows].shape and got.flags.c_contiguous


def test_a_reward_of_one_objective_sums_its_terms_as_a_vector_of_one_column() -> None:
    scene = _scene("box")
    rewards = Rewards.model_validate(
        {"terms": [{"kind": "time_penalty", "weight": 0.5}, {"kind": "ground_collision"}]}
    )
    n = 40
    fn = RewardFunction(rewards, scene, n, np.random.default_rng(0))
    position = np.zeros((n, 3))
    position[::3, 2] = -1.0  # on the ground: a penalty of -1 and the time penalty
    after = _frame(position, np.zeros((n, 3)), np.ones(n, np.int64))
    events = detect_events(after, scene, Termination(max_steps=50))
    out = fn(Transition(after, after, events, 0.1, 50))
    assert out.vector.shape == (n, 1) and out.vector.flags.c_contiguous
    np.testing.assert_array_equal(out.reward, out.vector.sum(axis=1))
    expected = 0.0 + out.terms["time_penalty"] + out.terms["ground_collision"]
    np.testing.assert_array_equal(out.reward, expected)
    assert not np.shares_memory(out.reward, out.vector)
