"""Swept contact tests: nothing is passed through between two decisions.

The geometry is chosen so that the decision's end points (and, for the simulator test, every
decision's end point) keep clear of the solid while the path crosses it: a point test misses
the contact, the swept test must not.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uavspec import load_spec
from uavspec.envs.core import BatchedSim
from uavspec.sim import _jit
from uavspec.sim.events import detect_events
from uavspec.sim.geometry import obstacle_clearance
from uavspec.sim.sweep import segment_point_distance, swept_obstacle_contact
from uavspec.sim.types import OUTCOMES, BodyState, Frame, ObstacleArrays, SceneInfo
from uavspec.spec.task import Termination

BACKENDS = ["numba", "numpy"]
RADIUS = 0.25  # m, the body's collision radius


def obstacles(cylinders=(), boxes=(), spheres=(), n: int = 1) -> ObstacleArrays:
    def tile(rows, width):
        arr = np.asarray(rows, dtype=np.float64).reshape(1, -1, width)
        return np.repeat(arr, n, 0), np.ones((n, arr.shape[1]), dtype=bool)

    return ObstacleArrays(*tile(cylinders, 4), *tile(boxes, 6), *tile(spheres, 4))


def scene() -> SceneInfo:
    return SceneInfo(
        world_shape="box", world_x=(-50.0, 50.0), world_y=(-50.0, 50.0), world_center=(0.0, 0.0),
        world_radius=50.0, ground=0.0, ceiling=30.0, target_radius=1.0, trigger_margin=0.5,
        collision_radius=RADIUS, action_names=("vx", "vy", "vz", "yaw_rate"),
        control_period=0.1, max_steps=100,
    )  # fmt: skip


def frame(position, obs: ObstacleArrays, target=(40.0, 0.0, 5.0)) -> Frame:
    p = np.asarray(position, dtype=np.float64).reshape(1, 3)
    body = BodyState(p, np.zeros((1, 3)), np.array([[1.0, 0, 0, 0]]), np.zeros((1, 3)))
    return Frame(body, np.asarray([target], dtype=np.float64), obs, np.zeros((1, 4)), np.ones(1))


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_thin_trunk_between_two_decisions_is_a_crash(backend: str) -> None:
    trunk = obstacles(cylinders=[(0.0, 0.0, 0.1, 10.0)])  # 0.2 m wide, 10 m tall
    start, end = np.array([-0.6, 0.0, 5.0]), np.array([0.6, 0.0, 5.0])  # 12 m/s x 0.1 s
    ends = np.stack([start, end])
    assert np.all(obstacle_clearance(ends, obstacles(cylinders=[(0, 0, 0.1, 10)], n=2)) > RADIUS)
    path = np.stack([start, end])[:, None, :]  # one segment, aligned to straddle the trunk
    with _jit.use_backend(backend):
        assert swept_obstacle_contact(path, trunk, RADIUS).tolist() == [[True]]
        events = detect_events(frame(end, trunk), scene(), Termination(), path)
        point = detect_events(frame(end, trunk), scene(), Termination())
    assert events.crash_obstacle.tolist() == [True] and events.terminated.tolist() == [True]
    assert point.crash_obstacle.tolist() == [False]  # what a per-decision test saw


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_target_passed_through_is_reached(backend: str) -> None:
    target = (0.0, 0.0, 5.0)
    path = np.array([[-1.5, 0.3, 5.0], [1.5, 0.3, 5.0]])[:, None, :]  # both ends 1.5 m away
    with _jit.use_backend(backend):
        events = detect_events(
            frame(path[-1, 0], obstacles(), target), scene(), Termination(), path
        )
        point = detect_events(frame(path[-1, 0], obstacles(), target), scene(), Termination())
    assert events.success.tolist() == [True]
    assert point.success.tolist() == [False]


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_first_event_on_the_path_wins(backend: str) -> None:
    """Through the target, then into a trunk within one decision: success, not a crash; and
    the other way round."""
    trunk = obstacles(cylinders=[(3.0, 0.0, 0.3, 10.0)])
    to_tree = np.array([[0.0, 0.0, 5.0], [1.5, 0.0, 5.0], [3.0, 0.0, 5.0]])[:, None, :]
    with _jit.use_backend(backend):
        first_target = detect_events(
            frame(to_tree[-1, 0], trunk, (1.0, 0.0, 5.0)), scene(), Termination(), to_tree
        )
        first_tree = detect_events(
            frame(to_tree[-1, 0], trunk, (4.2, 0.0, 5.0)), scene(), Termination(), to_tree
        )
    assert first_target.success.tolist() == [True]
    assert first_target.crash_obstacle.tolist() == [False]
    assert first_tree.crash_obstacle.tolist() == [True] and first_tree.success.tolist() == [False]


@pytest.mark.parametrize("backend", BACKENDS)
def test_boxes_and_spheres_are_swept_too(backend: str) -> None:
    wall = obstacles(boxes=[(0.0, 0.0, 5.0, 0.05, 5.0, 5.0)], spheres=[(10.0, 0.0, 5.0, 0.1)])
    path = np.array([[-0.6, 0.0, 5.0], [0.6, 0.0, 5.0], [9.4, 0.0, 5.0], [10.6, 0.0, 5.0]])
    with _jit.use_backend(backend):
        contact = swept_obstacle_contact(path[:, None, :], wall, RADIUS)
    assert contact[:, 0].tolist() == [True, False, True]


def test_backends_agree_and_match_a_dense_sampling() -> None:
    """Random segments among random cylinders, boxes and spheres: the numba kernel and the numpy
    reference give the same contacts, and both agree with the smallest clearance of 2001
    points along each segment (up to the sampling's resolution)."""
    rng = np.random.default_rng(3)
    n, r_seg = 400, 6
    cyl = np.concatenate([rng.uniform(-4, 4, (n, 5, 2)), rng.uniform(0.1, 1, (n, 5, 1)),
                          rng.uniform(2, 8, (n, 5, 1))], axis=2)  # fmt: skip
    box = np.concatenate([rng.uniform(-4, 4, (n, 2, 3)), rng.uniform(0.1, 1, (n, 2, 3))], axis=2)
    sph = np.concatenate([rng.uniform(-4, 4, (n, 2, 3)), rng.uniform(0.1, 1, (n, 2, 1))], axis=2)
    mask = rng.random((n, 9)) < 0.8
    obs = ObstacleArrays(cyl, mask[:, :5], box, mask[:, 5:7], sph, mask[:, 7:])
    path = np.cumsum(rng.normal(0, 0.7, (r_seg + 1, n, 3)), axis=0)
    path[..., 2] += 5.0
    with _jit.use_backend("numba"):
        fast = swept_obstacle_contact(path, obs, RADIUS)
    with _jit.use_backend("numpy"):
        reference = swept_obstacle_contact(path, obs, RADIUS)
        t = np.linspace(0.0, 1.0, 2001)
        dense = np.empty((r_seg, n))
        for k in range(r_seg):
            points = path[k][None] + t[:, None, None] * (path[k + 1] - path[k])[None]
            dense[k] = np.min([obstacle_clearance(p, obs) for p in points], axis=0)
    assert np.array_equal(fast, reference)
    length = np.linalg.norm(np.diff(path, axis=0), axis=2)
    slack = length / 2000  # the largest gap between two sampled points
    assert np.all(fast[dense <= RADIUS])  # no contact the sampling finds is missed
    assert np.all(dense[fast] <= RADIUS + slack[fast])  # and none is invented
    assert 0.05 < fast.mean() < 0.95  # the case exercises both answers


def test_segment_point_distance_known_answers() -> None:
    a, b = np.array([0.0, 0, 0]), np.array([2.0, 0, 0])
    c = np.array([[1.0, 1, 0], [-1.0, 0, 0], [3.0, 0, 4], [0.5, 0, 0]])
    assert np.allclose(segment_point_distance(a, b, c), [1.0, 1.0, np.hypot(1, 4), 0.0])
    assert np.allclose(segment_point_distance(a, a, c[:1]), [np.sqrt(2)])  # a point


SPEC = """
name: tunnel
seed: 0
scenario:
  world: {shape: box, x: [-30, 30], y: [-10, 10], ground: 0.0, ceiling: 20.0}
  obstacles:
    fixed:
      - {kind: cylinder, position: [X, 0.0], radius: 0.1, height: 15.0}
  target: {spawn: {kind: fixed, position: [25, 0, 5]}, radius: 1.0}
  physics: {dt: 0.02, action_repeat: 5}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: acceleration, max_accel: 200.0, drag: 0.0, radius: 0.25}
      spawn: {kind: fixed, position: [0, 0, 5]}
sensors:
  - {kind: target_relative}
rewards:
  terms:
    - {kind: obstacle_collision, weight: 1.0}
termination: {max_steps: 50}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_simulator_registers_a_crash_between_decisions(tmp_path: Path, backend: str) -> None:
    """Full thrust forward: the trunk stands where the body passes between two decision ends
    (every end point keeps clear of it); the episode must end in crash_obstacle."""
    probe = tmp_path / "probe.yaml"
    probe.write_text(SPEC.replace("X", "29.0"))  # out of the way: record the decision ends
    with _jit.use_backend(backend):
        sim = BatchedSim(load_spec(probe), 1, seed=0)
        sim.reset()
        ends = [sim.frame.body.position[0, 0]]
        for _ in range(3):
            sim.step(np.array([[1.0, 0.0, 0.0, 0.0]]))
            ends.append(sim.frame.body.position[0, 0])
        assert ends[3] - ends[2] > 1.0  # faster than a trunk's diameter per decision
        x = 0.5 * (ends[2] + ends[3])  # between the 2nd and 3rd decision ends, clear of both
        assert min(x - ends[2], ends[3] - x) > 0.1 + 0.25
        spec_file = tmp_path / "tunnel.yaml"
        spec_file.write_text(SPEC.replace("X", repr(float(x))))
        sim = BatchedSim(load_spec(spec_file), 1, seed=0)
        sim.reset()
        outcomes = []
        for _ in range(3):
            result = sim.step(np.array([[1.0, 0.0, 0.0, 0.0]]))
            outcomes.append(OUTCOMES[int(result.outcome[0])])
    assert outcomes == ["running", "running", "crash_obstacle"]
