"""The events table: one env per situation, compared as whole arrays, under both backends."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim import _jit
from uavspec.sim.events import detect_events
from uavspec.sim.types import BodyState, Events, Frame, ObstacleArrays, SceneInfo
from uavspec.spec.task import Termination


def scene(shape: str = "box") -> SceneInfo:
    return SceneInfo(
        world_shape=shape, world_x=(-20.0, 20.0), world_y=(-10.0, 10.0), world_center=(0.0, 0.0),
        world_radius=15.0, ground=1.0, ceiling=30.0, target_radius=1.5, trigger_margin=1.0,
        collision_radius=0.25, action_names=("vx", "vy", "vz", "yaw_rate"), control_period=0.1,
        max_steps=100,
    )  # fmt: skip


def frame(positions, steps, target=(10.0, 0.0, 5.0)) -> Frame:
    p = np.asarray(positions, dtype=np.float64)
    n = len(p)
    cyl = np.tile([[[0.0, 0.0, 1.0, 6.0]]], (n, 1, 1))  # trunk at the origin, r 1, up to z = 7
    obs = ObstacleArrays(cyl, np.ones((n, 1), bool), np.zeros((n, 0, 6)), np.zeros((n, 0), bool),
                         np.zeros((n, 0, 4)), np.zeros((n, 0), bool))  # fmt: skip
    q = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    body = BodyState(p, np.zeros((n, 3)), q, np.zeros((n, 3)))
    return Frame(body, np.tile(target, (n, 1)), obs, np.zeros((n, 4)), np.asarray(steps))


POSITIONS = [
    [5.0, 5.0, 5.0],  # 0 running
    [10.0, 1.4, 5.0],  # 1 success (1.4 <= 1.5)
    [10.0, 1.6, 5.0],  # 2 just outside the target
    [5.0, 5.0, 1.2],  # 3 ground: 1.2 - 0.25 <= 1
    [1.2, 0.0, 4.0],  # 4 obstacle contact: clearance 0.2 <= 0.25
    [2.0, 0.0, 4.0],  # 5 trigger: clearance 1.0 in (0.25, 1.25]
    [0.0, 0.0, 8.2],  # 6 trigger above the cap: clearance 1.2
    [25.0, 0.0, 5.0],  # 7 out of bounds in x
    [5.0, 5.0, 31.5],  # 8 above ground + ceiling
    [5.0, 5.0, 5.0],  # 9 timeout
]
STEPS = [3, 3, 3, 3, 3, 3, 3, 3, 3, 100]


@pytest.fixture(autouse=True, params=_jit.BACKENDS)
def backend(request: pytest.FixtureRequest):
    with _jit.use_backend(request.param):
        yield request.param


def flags(*on: int) -> np.ndarray:
    out = np.zeros(len(POSITIONS), dtype=bool)
    out[list(on)] = True
    return out


def test_events_table() -> None:
    ev = detect_events(frame(POSITIONS, STEPS), scene(), Termination(max_steps=100))
    np.testing.assert_array_equal(ev.success, flags(1))
    np.testing.assert_array_equal(ev.crash_ground, flags(3))
    np.testing.assert_array_equal(ev.crash_obstacle, flags(4))
    np.testing.assert_array_equal(ev.out_of_bounds, flags(7, 8))
    np.testing.assert_array_equal(ev.timeout, flags(9))
    np.testing.assert_array_equal(ev.obstacle_trigger, flags(5, 6))
    np.testing.assert_array_equal(ev.outcome_codes(), [0, 1, 0, 2, 3, 0, 0, 4, 4, 5])


def test_disabled_flags_suppress_events() -> None:
    term = Termination(max_steps=50, crash_ground=False, crash_obstacle=False, out_of_bounds=False)
    ev = detect_events(frame(POSITIONS, STEPS), scene(), term)
    none = flags()
    for name in ("crash_ground", "crash_obstacle", "out_of_bounds"):
        np.testing.assert_array_equal(getattr(ev, name), none)
    np.testing.assert_array_equal(ev.obstacle_trigger, flags(5, 6))  # contact never triggers
    np.testing.assert_array_equal(ev.timeout, flags(9))
    assert isinstance(ev, Events)


def test_cylinder_world_bounds() -> None:
    pos = [[14.0, 0.0, 5.0], [11.0, 11.0, 5.0], [0.0, -15.5, 5.0]]
    ev = detect_events(frame(pos, [0, 0, 0]), scene("cylinder"), Termination())
    np.testing.assert_array_equal(ev.out_of_bounds, [False, True, True])


@pytest.mark.parametrize("shape", ["box", "cylinder"])
def test_first_event_on_random_paths_agrees_across_backends(shape: str) -> None:
    """Paths of 5 physics steps wandering through the trunk, the target, the ground and the
    walls: the compiled first-event search gives the numpy reference's events."""
    rng = np.random.default_rng(7)
    n, steps = 400, 5
    start = rng.uniform([-22, -12, 0.5], [22, 12, 32], (n, 3))
    path = start + np.cumsum(rng.normal(0.0, 1.5, (steps + 1, n, 3)), axis=0)
    path[0] = start
    ends = frame(path[-1], rng.integers(0, 120, n))
    results = {}
    for name in _jit.BACKENDS:
        with _jit.use_backend(name):
            results[name] = detect_events(ends, scene(shape), Termination(max_steps=100), path)
    reference, compiled = results["numpy"], results["numba"]
    for field in ("success", "crash_ground", "crash_obstacle", "out_of_bounds", "timeout"):
        np.testing.assert_array_equal(getattr(compiled, field), getattr(reference, field))
    assert reference.outcome_codes().min() == 0 and len(set(reference.outcome_codes())) >= 5
