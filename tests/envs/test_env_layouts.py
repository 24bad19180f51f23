"""Spawns and targets keep ``keep_out`` from the trees in fixed layouts as in random ones."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.envs.factory import make_vec_env
from uavspec.spec.loader import load_spec

UNSEEN = "specs/sujecki2026/test_unseen.yaml"


def _surface_gaps(points: np.ndarray, cylinders: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Horizontal distance (N,) of each point to the nearest trunk surface of its env."""
    dx = cylinders[..., 0] - points[:, None, 0]
    dy = cylinders[..., 1] - points[:, None, 1]
    gap = np.hypot(dx, dy) - cylinders[..., 2]
    return np.where(mask, gap, np.inf).min(axis=1)


@pytest.mark.parametrize("layout_seed", [170, 171, None])
def test_targets_and_spawns_keep_out_of_the_trees(layout_seed: int | None) -> None:
    spec = load_spec(UNSEEN, {"scenario.obstacles.layout_seed": layout_seed})
    env = make_vec_env(spec, 300, seed=4)
    env.reset(seed=4)
    sim = env.sim
    trees, mask = sim.obstacles.cylinders, sim.obstacles.cylinder_mask
    if layout_seed is not None:  # one layout for every env
        np.testing.assert_array_equal(trees, np.broadcast_to(trees[:1], trees.shape))
    keep_out = spec.scenario.obstacles.keep_out
    assert _surface_gaps(sim.target, trees, mask).min() >= keep_out
    assert _surface_gaps(sim.state["position"], trees, mask).min() >= keep_out
    env.close()
