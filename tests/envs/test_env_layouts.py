"""Spawns and targets keep ``keep_out`` from the trees in fixed layouts as in random ones."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.envs.core import BatchedSim
from uavspec.envs.factory import make_vec_env
from uavspec.sim import _jit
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


def _layout(seed: int, num_envs: int, backend: str) -> np.ndarray:
    """The real trees (K, 4) of every env of a fresh sim, checked to be one layout."""
    spec = load_spec(UNSEEN)
    with _jit.use_backend(backend):
        sim = BatchedSim(spec, num_envs, seed=seed)
        sim.reset()
        first = _trees(sim)
        sim.reset(np.arange(num_envs) % 2 == 0)  # a partial reset keeps the layout
        np.testing.assert_array_equal(_trees(sim), first)
    assert np.all(first == first[:1])
    return first[0]


def _trees(sim: BatchedSim) -> np.ndarray:
    obs = sim.obstacles
    return obs.cylinders[obs.cylinder_mask].reshape(sim.num_envs, -1, 4)


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_layout_seed_fixes_the_trees_whatever_the_env_seed_and_count(backend: str) -> None:
    layouts = [_layout(seed, n, backend) for seed in (1, 2, 777) for n in (1, 16)]
    assert layouts[0].shape == (9, 4)  # test_unseen.yaml: 9 trees
    for other in layouts[1:]:
        np.testing.assert_array_equal(other, layouts[0])
    other_seed = load_spec(UNSEEN, {"scenario.obstacles.layout_seed": 171})
    sim = BatchedSim(other_seed, 1, seed=1)
    sim.reset()
    assert not np.array_equal(_trees(sim)[0], layouts[0])  # the seed does choose the layout
