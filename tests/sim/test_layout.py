"""Random tree layouts satisfy their constraints; seeds reproduce them."""

from __future__ import annotations

import numpy as np

from uavspec.sim.layout import sample_obstacles
from uavspec.spec.scenario import Obstacles, World

WORLD = World(x=(-30.0, 30.0), y=(-20.0, 20.0))


def pairwise_gap(trees: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(N, K, K) surface gap between real trees, inf on the diagonal and for masked ones."""
    d = np.hypot(
        trees[:, :, None, 0] - trees[:, None, :, 0], trees[:, :, None, 1] - trees[:, None, :, 1]
    )
    gap = d - trees[:, :, None, 2] - trees[:, None, :, 2]
    real = mask[:, :, None] & mask[:, None, :] & ~np.eye(mask.shape[1], dtype=bool)
    return np.where(real, gap, np.inf)


def test_constraints_hold_over_many_envs() -> None:
    cfg = Obstacles(
        count=(3, 12), radius=(0.3, 0.8), height=(4.0, 9.0), min_spacing=2.0, keep_out=3.0
    )
    n = 300
    rng = np.random.default_rng(1)
    keep = np.concatenate([rng.uniform(-25, 25, (n, 2, 2)), np.full((n, 2, 1), 2.0)], axis=2)
    obs = sample_obstacles(cfg, WORLD, n, rng, keep)
    trees, mask = obs.cylinders, obs.cylinder_mask
    assert trees.shape == (n, 12, 4) and mask.shape == (n, 12)
    count = mask.sum(axis=1)
    assert count.min() == 3 and count.max() == 12  # roomy world: every drawn tree is placed
    assert len(np.unique(count)) == 10
    assert np.all(pairwise_gap(trees, mask) >= 2.0)
    x, y, r, h = (trees[..., i][mask] for i in range(4))
    assert np.all((x - r >= -30) & (x + r <= 30) & (y - r >= -20) & (y + r <= 20))
    assert np.all((r >= 0.3) & (r <= 0.8) & (h >= 4.0) & (h <= 9.0))
    d = np.hypot(
        trees[:, :, None, 0] - keep[:, None, :, 0], trees[:, :, None, 1] - keep[:, None, :, 1]
    )
    assert np.all((d - trees[..., 2:3])[mask] >= 3.0)
    np.testing.assert_array_equal(trees[~mask], 0.0)
    assert obs.boxes.shape == (n, 0, 8) and obs.spheres.shape == (n, 0, 4)


def test_same_seed_same_layout_and_envs_differ() -> None:
    cfg = Obstacles(count=(2, 6))
    keep = np.zeros((5, 1, 3))
    a = sample_obstacles(cfg, WORLD, 5, np.random.default_rng(3), keep)
    b = sample_obstacles(cfg, WORLD, 5, np.random.default_rng(3), keep)
    c = sample_obstacles(cfg, WORLD, 5, np.random.default_rng(4), keep)
    np.testing.assert_array_equal(a.cylinders, b.cylinders)
    np.testing.assert_array_equal(a.cylinder_mask, b.cylinder_mask)
    assert not np.array_equal(a.cylinders, c.cylinders)
    assert not np.array_equal(a.cylinders[0], a.cylinders[1])


def test_layout_seed_is_identical_in_every_env_and_ignores_rng() -> None:
    cfg = Obstacles(count=(4, 9), layout_seed=11)
    keep = np.random.default_rng(0).uniform(-10, 10, (6, 2, 3))
    a = sample_obstacles(cfg, WORLD, 6, np.random.default_rng(1), keep)
    b = sample_obstacles(cfg, WORLD, 2, np.random.default_rng(2), keep[:2])
    np.testing.assert_array_equal(a.cylinders, np.repeat(a.cylinders[:1], 6, axis=0))
    np.testing.assert_array_equal(a.cylinder_mask, np.repeat(a.cylinder_mask[:1], 6, axis=0))
    np.testing.assert_array_equal(a.cylinders[:2], b.cylinders)
    trees, mask = a.cylinders[0], a.cylinder_mask[0]
    d = np.hypot(trees[:, None, 0] - keep[0, None, :, 0], trees[:, None, 1] - keep[0, None, :, 1])
    assert np.all((d - trees[:, 2:3])[mask] >= cfg.keep_out)  # against env 0's points


def test_fixed_obstacles_first_and_spaced_from_trees() -> None:
    cfg = Obstacles.model_validate({
        "fixed": [
            {"kind": "cylinder", "position": [0.0, 0.0], "radius": 2.0, "height": 10.0},
            {"kind": "box", "center": [10.0, 5.0, 1.0], "size": [4.0, 2.0, 2.0]},
            {"kind": "sphere", "center": [-10.0, -5.0, 6.0], "radius": 1.5},
        ],
        "count": 8, "min_spacing": 1.5,
    })  # fmt: skip
    n = 50
    obs = sample_obstacles(cfg, WORLD, n, np.random.default_rng(5), np.zeros((n, 0, 3)))
    np.testing.assert_array_equal(obs.cylinders[:, 0], np.tile([0.0, 0.0, 2.0, 10.0], (n, 1)))
    np.testing.assert_array_equal(
        obs.boxes, np.tile([10.0, 5.0, 1.0, 2.0, 1.0, 1.0, 1.0, 0.0], (n, 1, 1))
    )
    np.testing.assert_array_equal(obs.spheres, np.tile([-10.0, -5.0, 6.0, 1.5], (n, 1, 1)))
    assert obs.cylinder_mask.all() and obs.box_mask.all() and obs.sphere_mask.all()
    assert np.all(pairwise_gap(obs.cylinders, obs.cylinder_mask) >= 1.5)
    t = obs.cylinders[:, 1:]
    qx = np.maximum(np.abs(t[..., 0] - 10.0) - 2.0, 0.0)
    qy = np.maximum(np.abs(t[..., 1] - 5.0) - 1.0, 0.0)
    assert np.all(np.hypot(qx, qy) - t[..., 2] >= 1.5)
    assert np.all(np.hypot(t[..., 0] + 10.0, t[..., 1] + 5.0) - 1.5 - t[..., 2] >= 1.5)


def test_cylinder_world_and_region() -> None:
    world = World(shape="cylinder", center=(5.0, -5.0), radius=15.0)
    cfg = Obstacles(count=10, radius=(0.5, 0.5), min_spacing=1.0, keep_out=0.0)
    obs = sample_obstacles(cfg, world, 100, np.random.default_rng(2), np.zeros((100, 0, 3)))
    t, m = obs.cylinders, obs.cylinder_mask
    assert m.all()
    assert np.all(np.hypot(t[..., 0] - 5.0, t[..., 1] + 5.0) + 0.5 <= 15.0)
    boxed = Obstacles(count=10, region_x=(0.0, 10.0), region_y=(-20.0, -12.0), min_spacing=0.5)
    obs = sample_obstacles(boxed, world, 100, np.random.default_rng(2), np.zeros((100, 0, 3)))
    t, m = obs.cylinders, obs.cylinder_mask
    x, y, r = t[..., 0][m], t[..., 1][m], t[..., 2][m]
    assert np.all((x >= 0) & (x <= 10) & (y >= -20) & (y <= -12))
    assert np.all(np.hypot(x - 5.0, y + 5.0) + r <= 15.0)


def test_crowded_region_masks_unplaceable_trees() -> None:
    world = World(x=(-3.0, 3.0), y=(-3.0, 3.0))
    cfg = Obstacles(count=10, radius=(0.5, 0.5), min_spacing=2.0, keep_out=0.0)
    obs = sample_obstacles(cfg, world, 40, np.random.default_rng(0), np.zeros((40, 0, 3)))
    count = obs.cylinder_mask.sum(axis=1)
    # centres 3 m apart in a 5 m square: at most 6 fit (optimal packing), so slots are masked
    assert count.min() >= 1 and count.max() <= 6
    assert np.all(pairwise_gap(obs.cylinders, obs.cylinder_mask) >= 2.0)


def test_no_trees() -> None:
    obs = sample_obstacles(Obstacles(), WORLD, 3, np.random.default_rng(0), np.zeros((3, 1, 3)))
    assert obs.cylinders.shape == (3, 0, 4) and obs.cylinder_mask.shape == (3, 0)
