"""The compiled kernels agree with the numpy reference and compute every env on its own."""

from __future__ import annotations

from typing import get_args

import numpy as np
import pytest

from uavspec.sensors._pipeline import ObservationPipeline, build_sensors
from uavspec.sensors.altitude import AltitudeConfig
from uavspec.sensors.base import SensorConfig
from uavspec.sensors.imu import ImuConfig
from uavspec.sensors.rays import RaysConfig, ray_directions
from uavspec.sensors.target_relative import TargetRelativeConfig
from uavspec.sim import _jit
from uavspec.sim._geometry_kernel import ray_fan, ray_groups
from uavspec.sim.dynamics.quadrotor import Control, Quadrotor, QuadrotorConfig
from uavspec.sim.geometry import Walls, cast_rays, obstacle_clearance
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, Frame, ObstacleArrays, SceneInfo, State

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")

MODES: tuple[str, ...] = get_args(Control)


def random_state(model: Quadrotor, n: int, rng: np.random.Generator) -> State:
    """Tilted, spinning, moving states with full integrators and rotors off hover."""
    state = model.initial_state(rng.uniform(-5, 5, (n, 3)), rng.uniform(-3, 3, n))
    q = rng.normal(size=(n, 4))
    state["quaternion"] = q / np.linalg.norm(q, axis=1, keepdims=True)
    state["velocity"] = rng.normal(0, 3, (n, 3))
    state["angular_velocity"] = rng.normal(0, 2, (n, 3))
    state["rotor_speed"] = rng.uniform(200, 1000, (n, 4))
    for key in ("angular_acceleration", "velocity_reference", "velocity_integral"):
        state[key] = rng.normal(0, 2, (n, 3))
    state["rate_integral"] = rng.normal(0, 5, (n, 3))
    return state


def both(
    model: Quadrotor, state: State, action: np.ndarray, wind: np.ndarray, dt: float
) -> tuple[State, State]:
    with _jit.use_backend("numba"):
        fast = model.step(state, action, wind, dt)
    with _jit.use_backend("numpy"):
        ref = model.step(state, action, wind, dt)
    return fast, ref


@pytest.mark.parametrize("mode", MODES)
def test_quadrotor_kernel_matches_numpy_reference(mode: str) -> None:
    model = Quadrotor(QuadrotorConfig(control=mode))
    rng = np.random.default_rng(7)
    n = 200
    state = random_state(model, n, rng)
    action = rng.uniform(-1.3, 1.3, (n, 4))  # beyond [-1, 1] too: both clip
    wind = rng.normal(0, 3, (n, 3))
    for dt in (0.005, 0.02, 0.1):  # 1, 4 and 20 inner steps
        fast, ref = both(model, state, action, wind, dt)
        assert fast.keys() == ref.keys()
        for key in ref:
            np.testing.assert_allclose(fast[key], ref[key], rtol=1e-10, atol=1e-10, err_msg=key)


@pytest.mark.parametrize("mode", MODES)
def test_quadrotor_kernel_follows_the_reference_over_a_rollout(mode: str) -> None:
    model = Quadrotor(QuadrotorConfig(control=mode))
    rng = np.random.default_rng(3)
    n = 32
    fast = ref = model.initial_state(
        rng.uniform(-5, 5, (n, 3)) + np.array([0.0, 0.0, 20.0]), rng.uniform(-3, 3, n)
    )
    for _ in range(25):
        action, wind = rng.uniform(-1, 1, (n, 4)), rng.normal(0, 2, (n, 3))
        with _jit.use_backend("numba"):
            fast = model.step(fast, action, wind, 0.02)
        with _jit.use_backend("numpy"):
            ref = model.step(ref, action, wind, 0.02)
    for key in ref:
        np.testing.assert_allclose(fast[key], ref[key], rtol=1e-8, atol=1e-8, err_msg=key)


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("mode", MODES)
def test_quadrotor_kernel_results_do_not_depend_on_n(mode: str, threads: int) -> None:
    model = Quadrotor(QuadrotorConfig(control=mode))
    rng = np.random.default_rng(11)
    n = _jit.PARALLEL_MIN_ENVS + 44  # large enough for the threaded variant
    state = random_state(model, n, rng)
    action, wind = rng.uniform(-1, 1, (n, 4)), rng.normal(0, 2, (n, 3))
    previous = _jit.threads()
    _jit.set_threads(threads)
    try:
        with _jit.use_backend("numba"):
            batch = model.step(state, action, wind, 0.02)
            rows = [3, 100, n - 1]
            singles = [
                model.step({k: v[i : i + 1] for k, v in state.items()}, action[i : i + 1],
                           wind[i : i + 1], 0.02)
                for i in rows
            ]  # fmt: skip
    finally:
        _jit.set_threads(previous)
    for key in batch:
        np.testing.assert_array_equal(batch[key][rows], np.concatenate([s[key] for s in singles]))


@pytest.mark.parametrize("backend", _jit.BACKENDS)
@pytest.mark.parametrize("mode", MODES)
def test_quadrotor_step_repeated_equals_repeated_steps(mode: str, backend: str) -> None:
    model = Quadrotor(QuadrotorConfig(control=mode))
    rng = np.random.default_rng(5)
    n = 40
    state = random_state(model, n, rng)
    action, winds = rng.uniform(-1, 1, (n, 4)), rng.normal(0, 2, (5, n, 3))
    with _jit.use_backend(backend):
        fused = model.step_repeated(state, action, winds, 0.02)
        looped = state
        for wind in winds:
            looped = model.step(looped, action, wind, 0.02)
    for key in looped:
        np.testing.assert_array_equal(fused[key], looped[key], err_msg=key)


def test_quadrotor_kernel_does_not_mutate_inputs() -> None:
    model = Quadrotor(QuadrotorConfig(control="velocity"))
    rng = np.random.default_rng(0)
    state = random_state(model, 5, rng)
    copy = {k: v.copy() for k, v in state.items()}
    action, wind = rng.uniform(-1, 1, (5, 4)), rng.normal(0, 1, (5, 3))
    action_copy = action.copy()
    with _jit.use_backend("numba"):
        model.step(state, action, wind, 0.02)
    for key in state:
        np.testing.assert_array_equal(state[key], copy[key], err_msg=key)
    np.testing.assert_array_equal(action, action_copy)


def random_obstacles(n: int, rng: np.random.Generator) -> ObstacleArrays:
    cyl = np.concatenate(
        [rng.uniform(-15, 15, (n, 12, 2)), rng.uniform(0.3, 2, (n, 12, 1)),
         rng.uniform(2, 12, (n, 12, 1))], axis=2,
    )  # fmt: skip
    yaw = rng.uniform(-np.pi, np.pi, (n, 3, 1)) * (rng.random((n, 3, 1)) < 0.7)  # some at 0
    box = np.concatenate(
        [rng.uniform(-15, 15, (n, 3, 3)), rng.uniform(0.3, 3, (n, 3, 3)), np.cos(yaw), np.sin(yaw)],
        2,
    )
    sph = np.concatenate([rng.uniform(-15, 15, (n, 2, 3)), rng.uniform(0.3, 3, (n, 2, 1))], 2)
    return ObstacleArrays(
        cyl, rng.random((n, 12)) < 0.8, box, rng.random((n, 3)) < 0.7, sph, rng.random((n, 2)) < 0.7
    )


WALLS = [None, Walls("box", (-15.0, 15.0), (-12.0, 16.0)), Walls("cylinder", center=(1.0, -2.0), radius=14.0)]  # fmt: skip


@pytest.mark.parametrize("ceiling", [None, 12.0])
@pytest.mark.parametrize("walls", WALLS, ids=["no_walls", "box", "cylinder"])
def test_ray_kernel_matches_numpy_reference(walls: Walls | None, ceiling: float | None) -> None:
    rng = np.random.default_rng(5)
    n, r = 300, 19
    obstacles = random_obstacles(n, rng)
    origins = np.concatenate([rng.uniform(-17, 17, (n, 2)), rng.uniform(-1, 13, (n, 1))], 1)
    directions = rng.normal(size=(n, r, 3))
    directions[:, 0] = [0.0, 0.0, -1.0]  # straight down: no horizontal part
    directions[:, 1] = [1.0, 0.0, 0.0]  # horizontal: no vertical part
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    target = rng.uniform(-10, 10, (n, 3))
    args = (origins, directions, 18.0, 0.5, obstacles, target, 1.5)
    with _jit.use_backend("numba"):
        dist, tag = cast_rays(*args, ceiling=ceiling, walls=walls)
    with _jit.use_backend("numpy"):
        ref_dist, ref_tag = cast_rays(*args, ceiling=ceiling, walls=walls)
    assert dist.dtype == ref_dist.dtype and tag.dtype == ref_tag.dtype
    assert len(np.unique(ref_tag)) >= 4  # the scene exercises most tags
    np.testing.assert_array_equal(tag, ref_tag)
    np.testing.assert_allclose(dist, ref_dist, rtol=1e-12, atol=1e-10)
    with _jit.use_backend("numba"):  # every env on its own
        d1, t1 = cast_rays(
            origins[7:8], directions[7:8], 18.0, 0.5, obstacles.take(np.arange(7, 8)), target[7:8],
            1.5, ceiling=ceiling, walls=walls,
        )  # fmt: skip
    np.testing.assert_array_equal(d1[0], dist[7])
    np.testing.assert_array_equal(t1[0], tag[7])


def test_clearance_kernel_matches_numpy_reference() -> None:
    rng = np.random.default_rng(9)
    n = 400
    obstacles = random_obstacles(n, rng)
    points = np.concatenate([rng.uniform(-16, 16, (n, 2)), rng.uniform(-1, 14, (n, 1))], 1)
    points[:5] = obstacles.cylinders[:5, 0, :3] * [1, 1, 0] + [0, 0, 1]  # inside a trunk
    with _jit.use_backend("numba"):
        fast = obstacle_clearance(points, obstacles, ground=0.5)
        none = obstacle_clearance(points[:3], ObstacleArrays.empty(3))
    with _jit.use_backend("numpy"):
        ref = obstacle_clearance(points, obstacles, ground=0.5)
    np.testing.assert_allclose(fast, ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(none, np.full(3, np.inf))


def test_ray_groups_join_one_azimuth_at_every_elevation() -> None:
    local = ray_directions((0.0, -30.0, 30.0), (-20.0, 0.0, 20.0))  # layer by layer
    local = np.concatenate([local, [[0.0, 0.0, 1.0]]])  # straight up: its own group
    members, starts = ray_groups(local, len(local))
    np.testing.assert_array_equal(members, [0, 3, 6, 1, 4, 7, 2, 5, 8, 9])
    np.testing.assert_array_equal(starts, [0, 3, 6, 9, 10])
    members, starts = ray_groups(None, 4)
    np.testing.assert_array_equal(members, [0, 1, 2, 3])
    np.testing.assert_array_equal(starts, [0, 1, 2, 3, 4])


def test_ray_fan_bounds_the_horizontal_directions() -> None:
    def azimuths(local: np.ndarray) -> list[float]:
        ends = local[ray_fan(local)]
        return np.round(np.degrees(np.arctan2(ends[:, 1], ends[:, 0])), 9).tolist()

    local = ray_directions((0.0, -30.0, 30.0, 70.0), (-20.0, 0.0, 20.0))
    assert azimuths(local) == [-30.0, 70.0]  # counter-clockwise from the first to the last
    assert azimuths(ray_directions((150.0, 180.0, -150.0), (0.0,))) == [150.0, -150.0]
    for spread in [(0.0, 90.0, 180.0, -90.0), (-100.0, 0.0, 100.0)]:  # wider than the limit
        np.testing.assert_array_equal(ray_fan(ray_directions(spread, (0.0,))), [-1, -1])
    up = np.concatenate([local, [[0.0, 0.0, 1.0]]])
    np.testing.assert_array_equal(ray_fan(up), [-1, -1])  # a vertical ray: no fan
    np.testing.assert_array_equal(ray_fan(None), [-1, -1])


@pytest.mark.parametrize("ray_frame", ["heading", "body"])
def test_ray_sensor_kernel_matches_numpy_reference(ray_frame: str) -> None:
    """Several elevations per azimuth among many trunks: the grouped line tests (heading
    frame) give the reference's readings."""
    config = RaysConfig(
        rays_per_direction=3, elevations_deg=(-20.0, 0.0, 20.0), frame=ray_frame, max_length=20.0
    )
    (sensor,) = build_sensors([config], scene())
    f = frame(300, np.random.default_rng(8))
    if ray_frame == "body":  # tilted bodies
        q = np.random.default_rng(1).normal(size=(300, 4))
        body = BodyState(
            f.body.position, f.body.velocity, q / np.linalg.norm(q, axis=1, keepdims=True),
            f.body.angular_velocity,
        )  # fmt: skip
        f = Frame(body, f.target, f.obstacles, f.action, f.step)
    with _jit.use_backend("numba"):
        fast = sensor.read(f)
    with _jit.use_backend("numpy"):
        ref = sensor.read(f)
    width = len(config.tags) + 2
    hits = fast.reshape(300, -1, width)[..., 1]  # the obstacle column of each ray
    assert hits.sum() > 500  # many rays end on a trunk, box or sphere
    np.testing.assert_allclose(fast, ref, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize(
    "config",
    [ImuConfig(), ImuConfig(include_yaw=False), TargetRelativeConfig(),
     TargetRelativeConfig(frame="body", scale=7.0)],
    ids=["imu", "imu_no_yaw", "target_heading", "target_body"],
)  # fmt: skip
def test_body_sensor_kernels_match_numpy_reference(config: SensorConfig) -> None:
    (sensor,) = build_sensors([config], scene())
    rng = np.random.default_rng(12)
    f = frame(500, rng)
    q = rng.normal(size=(500, 4))  # any attitude, pitch up to +-90 deg
    f = Frame(
        BodyState(f.body.position, 5 * f.body.velocity, q / np.linalg.norm(q, axis=1, keepdims=True),
                  f.body.angular_velocity),
        2 * f.target, f.obstacles, f.action, f.step,
    )  # fmt: skip
    with _jit.use_backend("numba"):
        fast = sensor.read(f)
    with _jit.use_backend("numpy"):
        ref = sensor.read(f)
    assert fast.dtype == ref.dtype == np.float32 and fast.shape == ref.shape
    np.testing.assert_allclose(fast, ref, rtol=1e-6, atol=1e-7)


def test_backend_names_are_checked() -> None:
    with pytest.raises(ValueError, match="backend must be one of"):
        _jit.set_backend("cuda")
    before = _jit.backend()
    with _jit.use_backend("numpy"):
        assert _jit.backend() == "numpy"
        with _jit.use_backend("numba"):
            assert _jit.backend() == "numba"
        assert _jit.backend() == "numpy"
    assert _jit.backend() == before


def scene() -> SceneInfo:
    return SceneInfo(
        "box", (-20.0, 20.0), (-20.0, 20.0), (0.0, 0.0), 20.0, 0.0, 15.0, 1.5, 1.0, 0.3,
        ("a", "b"), 0.1, 100,
    )  # fmt: skip


def frame(n: int, rng: np.random.Generator) -> Frame:
    return Frame(
        body=BodyState(
            rng.uniform(-10, 10, (n, 3)) + np.array([0.0, 0.0, 10.0]), rng.normal(size=(n, 3)),
            quat_from_yaw(rng.uniform(-3, 3, n)), rng.normal(size=(n, 3)),
        ),
        target=rng.uniform(-10, 10, (n, 3)),
        obstacles=random_obstacles(n, rng),
        action=rng.uniform(-1, 1, (n, 2)),
        step=np.zeros(n, dtype=np.int64),
    )  # fmt: skip


def test_partial_reset_reads_only_those_envs_with_the_same_draws() -> None:
    configs = [
        RaysConfig(rays_per_direction=2, noise_std=0.1),
        TargetRelativeConfig(dropout=0.2),
        AltitudeConfig(stack=3),
    ]
    rng = np.random.default_rng(2)
    n = 40
    first, second = frame(n, rng), frame(n, rng)
    mask = rng.random(n) < 0.3
    partial = ObservationPipeline(build_sensors(configs, scene()), n, np.random.default_rng(4))
    full = ObservationPipeline(build_sensors(configs, scene()), n, np.random.default_rng(4))
    start = partial.reset(first, np.ones(n, dtype=bool))
    np.testing.assert_array_equal(start, full.reset(first, np.ones(n, dtype=bool)))
    obs = partial.reset(second, mask)
    every = full.reset(second, np.ones(n, dtype=bool))
    np.testing.assert_array_equal(obs[mask], every[mask])  # the reset envs: a full read's rows
    np.testing.assert_array_equal(obs[~mask], start[~mask])  # the others keep their history
    assert partial.rng.bit_generator.state == full.rng.bit_generator.state
