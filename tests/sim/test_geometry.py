"""Ray casts and clearances against hand-computed geometry."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim.geometry import (
    TAG_BOUNDARY,
    TAG_GROUND,
    TAG_NONE,
    TAG_OBSTACLE,
    TAG_TARGET,
    Walls,
    cast_rays,
    obstacle_clearance,
)
from uavspec.sim.types import ObstacleArrays

FAR_TARGET = np.array([[1e6, 1e6, 1e6]])


def obstacles(cyl=(), box=(), sph=(), n=1, cyl_mask=None) -> ObstacleArrays:
    def arr(rows, width):
        a = np.asarray(rows, dtype=np.float64).reshape(1, len(rows), width)
        return np.repeat(a, n, axis=0), np.ones((n, len(rows)), dtype=bool)

    c, cm = arr(cyl, 4)
    if cyl_mask is not None:
        cm = np.asarray(cyl_mask, dtype=bool).reshape(n, -1)
    return ObstacleArrays(c, cm, *arr(box, 6), *arr(sph, 4))


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def cast(origin, dirs, obs=None, max_length=50.0, target=FAR_TARGET, radius=1.0, **kw):
    origin = np.asarray(origin, dtype=np.float64).reshape(1, 3)
    dirs = unit(dirs).reshape(1, -1, 3)
    obs = obs or ObstacleArrays.empty(1)
    return cast_rays(origin, dirs, max_length, 0.0, obs, np.asarray(target).reshape(1, 3), radius,
                     **kw)  # fmt: skip


def test_ground_hit_at_h_over_sin_elevation() -> None:
    h = 3.0
    el = np.radians([-10.0, -30.0, -60.0, -90.0, 0.0, 20.0])
    dirs = np.stack([np.cos(el), np.zeros_like(el), np.sin(el)], axis=1)
    dist, tag = cast([0, 0, h], dirs)
    expect = np.array([h / np.sin(np.radians(d)) for d in (10, 30, 60, 90)] + [50.0, 50.0])
    np.testing.assert_allclose(dist[0], expect, rtol=1e-12)
    np.testing.assert_array_equal(tag[0], [TAG_GROUND] * 4 + [TAG_NONE] * 2)
    assert tag.dtype == np.int8 and dist.dtype == np.float64


def test_cylinder_side_hits_at_d_minus_r_and_chord() -> None:
    d, r = 10.0, 1.5
    obs = obstacles(cyl=[(d, 0.0, r, 8.0)])
    dist, tag = cast([0, 0, 2], [[1, 0, 0], [-1, 0, 0], [0, 1, 0]], obs)
    np.testing.assert_allclose(dist[0], [d - r, 50.0, 50.0])
    np.testing.assert_array_equal(tag[0], [TAG_OBSTACLE, TAG_NONE, TAG_NONE])
    # a ray offset by y0 from the axis meets the side at d - sqrt(r^2 - y0^2)
    dist, _ = cast([0, 1.0, 2], [[1, 0, 0]], obs)
    np.testing.assert_allclose(dist[0], [d - np.sqrt(r * r - 1.0)])


def test_cylinder_shorter_than_ray_height_is_missed() -> None:
    obs = obstacles(cyl=[(10.0, 0.0, 1.0, 1.5)])
    dist, tag = cast([0, 0, 2], [[1, 0, 0]], obs)
    np.testing.assert_array_equal(tag[0], [TAG_NONE])
    np.testing.assert_array_equal(dist[0], [50.0])


def test_cylinder_top_cap() -> None:
    # straight down onto the cap from z = 10 over a trunk 5 m tall
    obs = obstacles(cyl=[(4.5, 0.0, 1.0, 5.0)])
    dist, tag = cast([4.5, 0.3, 10], [[0, 0, -1]], obs)
    np.testing.assert_allclose(dist[0], [5.0])
    # 45 deg down from (0, 0, 10): passes over the rim (x = 3.5, z = 6.5), meets z = 5 at x = 5
    dist, tag = cast([0, 0, 10], [[1, 0, -1]], obs)
    np.testing.assert_allclose(dist[0], [5.0 * np.sqrt(2.0)])
    np.testing.assert_array_equal(tag[0], [TAG_OBSTACLE])
    # the same ray towards a farther trunk enters through the side at x = 7 (z = 3)
    obs = obstacles(cyl=[(8.0, 0.0, 1.0, 5.0)])
    dist, _ = cast([0, 0, 10], [[1, 0, -1]], obs)
    np.testing.assert_allclose(dist[0], [7.0 * np.sqrt(2.0)])


def test_box_faces() -> None:
    obs = obstacles(box=[(10.0, 0.0, 2.0, 1.0, 2.0, 1.5)])
    dist, tag = cast([0, 0, 2], [[1, 0, 0], [0, 1, 0]], obs)
    np.testing.assert_allclose(dist[0], [9.0, 50.0])
    np.testing.assert_array_equal(tag[0], [TAG_OBSTACLE, TAG_NONE])
    dist, _ = cast([10.5, 1.0, 10.0], [[0, 0, -1]], obs)  # top face at z = 3.5
    np.testing.assert_allclose(dist[0], [6.5])
    dist, _ = cast([10.0, -8.0, 2.0], [[0, 1, 0]], obs)  # the -y face at y = -2
    np.testing.assert_allclose(dist[0], [6.0])


def test_sphere_and_target() -> None:
    obs = obstacles(sph=[(0.0, 10.0, 3.0, 2.0)])
    dist, tag = cast([0, 0, 3], [[0, 1, 0], [0, -1, 0]], obs, target=[0, -6, 3], radius=1.5)
    np.testing.assert_allclose(dist[0], [8.0, 4.5])
    np.testing.assert_array_equal(tag[0], [TAG_OBSTACLE, TAG_TARGET])
    # off-centre: the chord of a ray at offset 1 from the centre starts sqrt(r^2 - 1) early
    dist, _ = cast([1, 0, 3], [[0, 1, 0]], obs)
    np.testing.assert_allclose(dist[0], [10.0 - np.sqrt(3.0)])


def test_nearest_of_several_wins() -> None:
    obs = obstacles(cyl=[(12.0, 0.0, 1.0, 8.0), (5.0, 0.0, 0.5, 8.0)],
                    box=[(20.0, 0.0, 2.0, 1.0, 1.0, 1.0)], sph=[(8.0, 0.0, 2.0, 1.0)])  # fmt: skip
    dist, tag = cast([0, 0, 2], [[1, 0, 0]], obs, target=[9.0, 0, 2], radius=1.0)
    np.testing.assert_allclose(dist[0], [4.5])
    np.testing.assert_array_equal(tag[0], [TAG_OBSTACLE])
    dist, tag = cast([0, 0, 2], [[1, 0, 0]], obs, target=[3.0, 0, 2], radius=1.0)
    np.testing.assert_allclose(dist[0], [2.0])
    np.testing.assert_array_equal(tag[0], [TAG_TARGET])
    # the ground in front of an obstacle
    dist, tag = cast([0, 0, 1], [[1, 0, -1]], obs)
    np.testing.assert_allclose(dist[0], [np.sqrt(2.0)])
    np.testing.assert_array_equal(tag[0], [TAG_GROUND])


def test_masked_obstacles_are_ignored() -> None:
    obs = obstacles(cyl=[(5.0, 0.0, 0.5, 8.0), (10.0, 0.0, 1.0, 8.0)], n=2,
                    cyl_mask=[[False, True], [False, False]])  # fmt: skip
    origins = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, 2.0]])
    dirs = np.tile(np.array([1.0, 0.0, 0.0]), (2, 1, 1))
    dist, tag = cast_rays(origins, dirs, 50.0, 0.0, obs, np.tile(FAR_TARGET, (2, 1)), 1.0)
    np.testing.assert_allclose(dist, [[9.0], [50.0]])
    np.testing.assert_array_equal(tag, [[TAG_OBSTACLE], [TAG_NONE]])


def test_max_length_caps_hits() -> None:
    obs = obstacles(cyl=[(30.0, 0.0, 1.0, 8.0)])
    dist, tag = cast([0, 0, 2], [[1, 0, 0], [1, 0, -0.2]], obs, max_length=20.0)
    np.testing.assert_allclose(dist[0], [20.0, 2.0 / np.sin(np.arctan(0.2))])
    np.testing.assert_array_equal(tag[0], [TAG_NONE, TAG_GROUND])


def test_boundary_ceiling_and_walls() -> None:
    box = Walls("box", x=(-50.0, 50.0), y=(-20.0, 30.0))
    dirs = [[1, 0, 0], [0, -1, 0], [0, 0, 1], [1, 1, 0]]
    dist, tag = cast([10, 0, 2], dirs, max_length=100.0, ceiling=40.0, walls=box)
    np.testing.assert_allclose(dist[0], [40.0, 20.0, 38.0, 30.0 * np.sqrt(2.0)])
    np.testing.assert_array_equal(tag[0], [TAG_BOUNDARY] * 4)
    disc = Walls("cylinder", center=(0.0, 0.0), radius=50.0)
    dist, tag = cast([10, 0, 2], [[0, 1, 0], [-1, 0, 0], [0, 0, 1]], max_length=100.0, walls=disc)
    np.testing.assert_allclose(dist[0], [np.sqrt(2400.0), 60.0, 100.0])
    np.testing.assert_array_equal(tag[0], [TAG_BOUNDARY, TAG_BOUNDARY, TAG_NONE])
    # without walls or ceiling the boundary is not cast
    dist, tag = cast([10, 0, 2], [[1, 0, 0]], max_length=100.0)
    np.testing.assert_array_equal(tag[0], [TAG_NONE])


def test_origin_inside_a_solid_hits_at_zero() -> None:
    obs = obstacles(cyl=[(0.0, 0.0, 1.0, 5.0)], box=[(20.0, 0.0, 2.0, 1.0, 1.0, 1.0)])
    dist, tag = cast([0.2, 0, 2], [[1, 0, 0], [0, 0, 1]], obs)
    np.testing.assert_array_equal(dist[0], [0.0, 0.0])
    np.testing.assert_array_equal(tag[0], [TAG_OBSTACLE, TAG_OBSTACLE])


def _random_scene(rng: np.random.Generator, n: int):
    c = np.concatenate([rng.uniform(-8, 8, (n, 6, 2)), rng.uniform(0.3, 1.5, (n, 6, 1)),
                        rng.uniform(1, 6, (n, 6, 1))], axis=2)  # fmt: skip
    b = np.concatenate([rng.uniform(-8, 8, (n, 3, 2)), rng.uniform(0.5, 4, (n, 3, 1)),
                        rng.uniform(0.3, 1.5, (n, 3, 3))], axis=2)  # fmt: skip
    s = np.concatenate([rng.uniform(-8, 8, (n, 3, 2)), rng.uniform(1, 5, (n, 3, 1)),
                        rng.uniform(0.3, 1.5, (n, 3, 1))], axis=2)  # fmt: skip
    return ObstacleArrays(c, rng.random((n, 6)) < 0.8, b, rng.random((n, 3)) < 0.8,
                          s, rng.random((n, 3)) < 0.8)  # fmt: skip


def test_random_scenes_agree_with_ray_marching() -> None:
    """Hits lie on a surface, nothing solid lies before them, and misses march clear."""
    rng = np.random.default_rng(7)
    n, r, length = 48, 24, 12.0
    obs = _random_scene(rng, n)
    origins = np.concatenate([rng.uniform(-9, 9, (n, 2)), rng.uniform(0.5, 6, (n, 1))], axis=1)
    dirs = unit(rng.normal(size=(n, r, 3)))
    dirs[:, :4, 2] = 0.0  # some exactly horizontal rays
    dirs[:, 4, :] = [0.0, 0.0, -1.0]  # and an exactly vertical one
    dirs = unit(dirs)
    dist, tag = cast_rays(origins, dirs, length, 0.0, obs, np.tile(FAR_TARGET, (n, 1)), 1.0)
    clear0 = obstacle_clearance(origins, obs)
    start_outside = np.repeat(clear0 > 1e-9, r)
    rep = obs.take(np.repeat(np.arange(n), r))
    o = np.repeat(origins, r, axis=0)
    d, t, hit = dirs.reshape(-1, 3), dist.reshape(-1), tag.reshape(-1) == TAG_OBSTACLE
    assert hit.mean() > 0.1
    surface = obstacle_clearance(o + t[:, None] * d, rep)
    np.testing.assert_allclose(surface[hit & start_outside], 0.0, atol=1e-9)
    before = np.full(t.shape, np.inf)
    for frac in np.linspace(0.0, 1.0, 400):  # the march stops just short of each hit
        p = o + (frac * (t - 1e-7))[:, None] * d
        before = np.minimum(before, obstacle_clearance(p, rep))
    assert np.all(before[start_outside] > -1e-12)
    missed = np.full(t.shape, np.inf)
    for s in np.linspace(0.0, length, 800):
        p = o + s * d
        missed = np.minimum(missed, np.where(p[:, 2] < 0, -1.0, obstacle_clearance(p, rep)))
    assert np.all(missed[tag.reshape(-1) == TAG_NONE] > -1e-12)
    ground = tag.reshape(-1) == TAG_GROUND
    np.testing.assert_allclose((o + t[:, None] * d)[ground, 2], 0.0, atol=1e-9)


def test_clearance_values() -> None:
    obs = obstacles(cyl=[(0.0, 0.0, 1.0, 4.0)], box=[(20.0, 0.0, 2.0, 1.0, 2.0, 2.0)],
                    sph=[(-20.0, 0.0, 5.0, 2.0)])  # fmt: skip
    obs = obs.take(np.zeros(8, dtype=np.int64))
    points = np.array([
        [3.0, 0.0, 2.0],    # beside the trunk: 3 - 1
        [0.0, 0.5, 7.0],    # above the cap: 7 - 4
        [4.0, 0.0, 8.0],    # off the rim: |(3, 4)|
        [0.5, 0.0, 3.5],    # inside: -min(1 - 0.5, 4 - 3.5, 3.5)
        [17.0, 0.0, 2.0],   # before the box face x = 19
        [22.0, 4.0, 6.0],   # off the box corner (21, 2, 4): |(1, 2, 2)|
        [-20.0, 0.0, 5.5],  # inside the sphere: 0.5 - 2
        [-20.0, 4.0, 5.0],  # outside the sphere: 4 - 2
    ])  # fmt: skip
    got = obstacle_clearance(points, obs)
    np.testing.assert_allclose(got, [2.0, 3.0, 5.0, -0.5, 2.0, 3.0, -1.5, 2.0])


@pytest.mark.parametrize("ground", [0.0, 3.0])
def test_clearance_of_trunk_follows_ground(ground: float) -> None:
    obs = obstacles(cyl=[(0.0, 0.0, 1.0, 4.0)])
    got = obstacle_clearance(np.array([[0.0, 0.0, ground + 6.0]]), obs, ground=ground)
    np.testing.assert_allclose(got, [2.0])


def test_clearance_without_obstacles_is_inf() -> None:
    points = np.zeros((3, 3))
    np.testing.assert_array_equal(obstacle_clearance(points, ObstacleArrays.empty(3)), np.inf)
    obs = obstacles(cyl=[(0.0, 0.0, 1.0, 4.0)], n=3, cyl_mask=[[False], [True], [False]])
    np.testing.assert_array_equal(obstacle_clearance(points, obs), [np.inf, -0.0, np.inf])
