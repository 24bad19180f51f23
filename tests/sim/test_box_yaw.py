"""Boxes turned about the vertical: known answers for rays, clearance and swept contacts, the
two backends agree on random turned boxes, and yaw 0 is the axis-aligned box bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim import _jit
from uavspec.sim.geometry import TAG_OBSTACLE, cast_rays, obstacle_clearance
from uavspec.sim.sweep import swept_obstacle_contact
from uavspec.sim.types import ObstacleArrays, oriented_boxes

BACKENDS = ["numba", "numpy"]
FAR = np.array([[1e6, 1e6, 1e6]])
S2 = np.sqrt(2.0)


def box(center, half, yaw_deg: float = 0.0) -> tuple[float, ...]:
    yaw = np.deg2rad(yaw_deg)
    return (*center, *half, float(np.cos(yaw)), float(np.sin(yaw)))


def boxes(*rows: tuple[float, ...], n: int = 1) -> ObstacleArrays:
    empty = ObstacleArrays.empty(n)
    b = np.repeat(np.asarray(rows, dtype=np.float64).reshape(1, len(rows), -1), n, axis=0)
    return ObstacleArrays(empty.cylinders, empty.cylinder_mask, b, np.ones(b.shape[:2], bool),
                          empty.spheres, empty.sphere_mask)  # fmt: skip


def cast(origin, directions, obstacles: ObstacleArrays) -> tuple[np.ndarray, np.ndarray]:
    d = np.asarray(directions, dtype=np.float64).reshape(1, -1, 3)
    d = d / np.linalg.norm(d, axis=2, keepdims=True)
    o = np.asarray(origin, dtype=np.float64).reshape(1, 3)
    return cast_rays(o, d, 50.0, 0.0, obstacles, FAR, 1.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_ray_meets_the_corner_of_a_box_turned_45_degrees(backend: str) -> None:
    """A 2 m cube at (10, 0) turned 45 degrees shows a corner to a ray along +x: it is hit at
    10 - sqrt(2), not at the axis-aligned face 9; a ray along +y through x = 10 meets the
    corner at y = -sqrt(2); a ray along a face normal, 4 sqrt(2) from the centre, meets that
    face 1 m (the half edge) short of the centre."""
    turned = boxes(box((10, 0, 5), (1, 1, 5), 45.0))
    straight = boxes(box((10, 0, 5), (1, 1, 5)))
    with _jit.use_backend(backend):
        dist, tag = cast([0, 0, 5], [[1, 0, 0], [0, 1, 0]], turned)
        side, _ = cast([10, -5, 5], [[0, 1, 0]], turned)
        face, _ = cast([10 - 4, -4, 5], [[1, 1, 0]], turned)  # towards the centre, along a normal
        flat, _ = cast([0, 0, 5], [[1, 0, 0]], straight)
    np.testing.assert_allclose(dist[0], [10 - S2, 50.0], rtol=1e-12)
    assert tag[0, 0] == TAG_OBSTACLE
    np.testing.assert_allclose(side[0], [5 - S2], rtol=1e-12)
    np.testing.assert_allclose(face[0], [4 * S2 - 1], rtol=1e-12)
    np.testing.assert_allclose(flat[0], [9.0], rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_clearance_near_a_turned_corner(backend: str) -> None:
    """A 2 m cube at the origin turned 45 degrees has its corners at distance sqrt(2) on the
    axes: 0.5 m beyond one is 0.5 m clear (1.414 - 1 + 0.5 axis-aligned); the point (1.2, 1.2),
    0.28 m off the axis-aligned corner, faces the turned cube's side, sqrt(2) 1.2 - 1 away."""
    points = np.array([[S2 + 0.5, 0.0, 0.0], [1.2, 1.2, 0.0], [0.0, 0.0, 0.5]])
    with _jit.use_backend(backend):
        turned = obstacle_clearance(points, boxes(box((0, 0, 0), (1, 1, 1), 45.0), n=3))
        straight = obstacle_clearance(points, boxes(box((0, 0, 0), (1, 1, 1)), n=3))
    np.testing.assert_allclose(turned, [0.5, S2 * 1.2 - 1.0, -0.5], rtol=1e-12)
    np.testing.assert_allclose(straight, [S2 - 0.5, np.hypot(0.2, 0.2), -0.5], rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_swept_segment_misses_the_straight_box_and_hits_the_turned_one(backend: str) -> None:
    """A segment along y = 1.3 passes 0.3 m from a 2 m cube (radius 0.25: a miss) and cuts the
    same cube turned 45 degrees (it reaches y = sqrt(2) at x = 0); its end points are clear of
    both."""
    path = np.array([[-3.0, 1.3, 5.0], [3.0, 1.3, 5.0]])[:, None, :]
    with _jit.use_backend(backend):
        straight = swept_obstacle_contact(path, boxes(box((0, 0, 5), (1, 1, 1))), 0.25)
        turned = swept_obstacle_contact(path, boxes(box((0, 0, 5), (1, 1, 1), 45.0)), 0.25)
    assert straight.tolist() == [[False]] and turned.tolist() == [[True]]


def random_turned(n: int, k: int, rng: np.random.Generator) -> ObstacleArrays:
    yaw = rng.uniform(-np.pi, np.pi, (n, k))
    yaw[:, 0] = 0.0  # one axis-aligned box per env among the turned ones
    rows = np.concatenate(
        [rng.uniform(-8, 8, (n, k, 3)), rng.uniform(0.3, 3, (n, k, 3)),
         np.cos(yaw)[..., None], np.sin(yaw)[..., None]], axis=2,
    )  # fmt: skip
    empty = ObstacleArrays.empty(n)
    return ObstacleArrays(empty.cylinders, empty.cylinder_mask, rows, rng.random((n, k)) < 0.9,
                          empty.spheres, empty.sphere_mask)  # fmt: skip


def test_backends_agree_on_random_turned_boxes() -> None:
    rng = np.random.default_rng(11)
    n, r = 300, 16
    obs = random_turned(n, 8, rng)
    origins = np.concatenate([rng.uniform(-10, 10, (n, 2)), rng.uniform(0.5, 8, (n, 1))], 1)
    directions = rng.normal(size=(n, r, 3))
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    path = np.cumsum(rng.normal(0, 0.8, (7, n, 3)), axis=0) + np.array([0.0, 0.0, 4.0])
    results = {}
    for backend in BACKENDS:
        with _jit.use_backend(backend):
            dist, tag = cast_rays(
                origins, directions, 20.0, 0.0, obs, np.broadcast_to(FAR, (n, 3)), 1.0
            )
            clear = obstacle_clearance(origins, obs)
            contact = swept_obstacle_contact(path, obs, 0.25)
        results[backend] = (dist, tag, clear, contact)
    (dist, tag, clear, contact), (rdist, rtag, rclear, rcontact) = (
        results["numba"],
        results["numpy"],
    )
    assert (tag == TAG_OBSTACLE).mean() > 0.1 and 0.05 < contact.mean() < 0.95
    np.testing.assert_array_equal(tag, rtag)
    np.testing.assert_allclose(dist, rdist, rtol=1e-12, atol=1e-10)
    np.testing.assert_allclose(clear, rclear, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(contact, rcontact)


def test_backends_agree_with_a_dense_sampling_of_the_clearance() -> None:
    """Every ray's hit point lies on a turned box's surface (clearance 0 there), and no point
    of the ray before it is inside one."""
    rng = np.random.default_rng(12)
    n, r = 100, 8
    obs = random_turned(n, 8, rng)
    origins = np.concatenate([rng.uniform(-10, 10, (n, 2)), rng.uniform(0.5, 8, (n, 1))], 1)
    clear0 = obstacle_clearance(origins, obs)
    origins, obs = origins[clear0 > 0], obs.take(clear0 > 0)
    directions = rng.normal(size=(len(origins), r, 3))
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    far = np.broadcast_to(FAR, origins.shape)
    with _jit.use_backend("numpy"):
        dist, tag = cast_rays(origins, directions, 30.0, -1e9, obs, far, 1.0)
        for j in range(r):
            hit = tag[:, j] == TAG_OBSTACLE
            at = origins + dist[:, j : j + 1] * directions[:, j]
            np.testing.assert_allclose(obstacle_clearance(at, obs)[hit], 0.0, atol=1e-9)
            for f in np.linspace(0.0, 0.999, 50):
                before = origins + f * dist[:, j : j + 1] * directions[:, j]
                assert np.all(obstacle_clearance(before, obs)[hit] > -1e-9)
    assert (tag == TAG_OBSTACLE).mean() > 0.1


@pytest.mark.parametrize("backend", BACKENDS)
def test_yaw_zero_is_the_axis_aligned_box_bit_for_bit(backend: str) -> None:
    """Rows with cos 1 and sin 0 give exactly what the six-column axis-aligned rows give."""
    rng = np.random.default_rng(13)
    n = 200
    six = np.concatenate([rng.uniform(-8, 8, (n, 3, 3)), rng.uniform(0.3, 3, (n, 3, 3))], 2)
    empty = ObstacleArrays.empty(n)
    mask = np.ones((n, 3), bool)
    a = ObstacleArrays(empty.cylinders, empty.cylinder_mask, six, mask, empty.spheres, empty.sphere_mask)  # fmt: skip
    b = ObstacleArrays(empty.cylinders, empty.cylinder_mask, oriented_boxes(six), mask, empty.spheres, empty.sphere_mask)  # fmt: skip
    origins = np.concatenate([rng.uniform(-10, 10, (n, 2)), rng.uniform(0.5, 8, (n, 1))], 1)
    directions = rng.normal(size=(n, 9, 3))
    directions[:, 0] = [0.0, -0.0, -1.0]
    directions[:, 1] = [-0.0, 1.0, 0.0]
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    far = np.broadcast_to(FAR, (n, 3))
    path = np.cumsum(rng.normal(0, 0.8, (5, n, 3)), axis=0) + np.array([0.0, 0.0, 4.0])
    with _jit.use_backend(backend):
        for obs_a, obs_b in [(a, b)]:
            for x, y in zip(cast_rays(origins, directions, 20.0, 0.0, obs_a, far, 1.0),
                            cast_rays(origins, directions, 20.0, 0.0, obs_b, far, 1.0), strict=True):  # fmt: skip
                np.testing.assert_array_equal(x, y)
            np.testing.assert_array_equal(obstacle_clearance(origins, obs_a), obstacle_clearance(origins, obs_b))  # fmt: skip
            np.testing.assert_array_equal(
                swept_obstacle_contact(path, obs_a, 0.25), swept_obstacle_contact(path, obs_b, 0.25)
            )
