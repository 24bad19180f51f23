"""The compiled ray reading equals the numpy path of ``Rays.read``."""

from __future__ import annotations

import numpy as np
import pytest
from sensor_scene import make_frame, make_scene

from uavspec.sensors.rays import Rays, RaysConfig
from uavspec.sim import _jit
from uavspec.sim.types import ObstacleArrays

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")


def random_obstacles(n: int, rng: np.random.Generator) -> ObstacleArrays:
    cyl = np.concatenate(
        [rng.uniform(-15, 15, (n, 10, 2)), rng.uniform(0.3, 2, (n, 10, 1)),
         rng.uniform(2, 12, (n, 10, 1))], axis=2,
    )  # fmt: skip
    yaw = rng.uniform(-np.pi, np.pi, (n, 2, 1)) * (rng.random((n, 2, 1)) < 0.7)  # some at 0
    box = np.concatenate(
        [rng.uniform(-15, 15, (n, 2, 3)), rng.uniform(0.3, 3, (n, 2, 3)), np.cos(yaw), np.sin(yaw)],
        2,
    )
    sph = np.concatenate([rng.uniform(-15, 15, (n, 2, 3)), rng.uniform(0.3, 3, (n, 2, 1))], 2)
    return ObstacleArrays(
        cyl, rng.random((n, 10)) < 0.8, box, rng.random((n, 2)) < 0.7, sph, rng.random((n, 2)) < 0.7
    )


CONFIGS = {
    "heading": RaysConfig(rays_per_direction=4, elevations_deg=[-30, 0, 25], max_length=15),
    "body": RaysConfig(rays_per_direction=3, elevations_deg=[-10, 10], frame="body"),
    "boundary": RaysConfig(
        angles_deg=[0, 45, 90, 180, -90],
        elevations_deg=[-60, 0, 60],
        tags=["obstacle", "boundary", "target"],
        max_length=25,
    ),
    "target_only": RaysConfig(rays_per_direction=2, tags=["target"]),
}


@pytest.mark.parametrize("shape", ["box", "cylinder"])
@pytest.mark.parametrize("name", CONFIGS)
def test_ray_reading_kernel_matches_numpy_reference(name: str, shape: str) -> None:
    rng = np.random.default_rng(3)
    n = 200
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    position = np.concatenate([rng.uniform(-16, 16, (n, 2)), rng.uniform(0.5, 14, (n, 1))], 1)
    frame = make_frame(
        position, attitude=q, target=position + rng.uniform(-5, 5, (n, 3)),
        obstacles=random_obstacles(n, rng),
    )  # fmt: skip
    sensor = Rays(CONFIGS[name], make_scene(shape))
    with _jit.use_backend("numba"):
        fast = sensor.read(frame)
        alone = sensor.read(make_frame(
            position[5:6], attitude=q[5:6], target=frame.target[5:6],
            obstacles=frame.obstacles.take(np.arange(5, 6)),
        ))  # fmt: skip
    with _jit.use_backend("numpy"):
        ref = sensor.read(frame)
    assert fast.dtype == ref.dtype == np.float32 and fast.shape == ref.shape
    per_ray = len(CONFIGS[name].tags) + 2
    onehot = ref.reshape(n, -1, per_ray)[..., :-1]
    assert len(np.unique(onehot.argmax(axis=2))) == per_ray - 1  # every tag and misses occur
    np.testing.assert_allclose(fast, ref, rtol=1e-6, atol=1e-6)
    np.testing.assert_array_equal(fast.reshape(n, -1, per_ray)[..., :-1], onehot)
    np.testing.assert_array_equal(alone[0], fast[5])  # every env on its own
