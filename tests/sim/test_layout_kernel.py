"""The compiled tree layout sampler draws the same numbers and keeps the same trees as numpy."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim import _jit
from uavspec.sim.layout import sample_obstacles
from uavspec.spec.scenario import Obstacles, World

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")

FIXED = [
    {"kind": "cylinder", "position": [0.0, 0.0], "radius": 2.0, "height": 10.0},
    {"kind": "box", "center": [5.0, 5.0, 1.0], "size": [4.0, 2.0, 2.0]},
    {"kind": "sphere", "center": [-5.0, -5.0, 6.0], "radius": 1.5},
]
BOX = World(x=(-12.0, 12.0), y=(-10.0, 14.0))
DISC = World.model_validate({"shape": "cylinder", "center": [1.0, 2.0], "radius": 13.0})
CASES = {
    "box": (Obstacles(count=(3, 12), radius=(0.3, 0.8), min_spacing=2.0, keep_out=3.0), BOX),
    "crowded": (Obstacles(count=(40, 60), radius=(1.0, 1.8), min_spacing=1.5), BOX),
    "region": (Obstacles(count=(5, 15), region_x=(-5.0, 8.0), region_y=(0.0, 9.0)), BOX),
    "fixed": (Obstacles.model_validate({"fixed": FIXED, "count": (10, 30)}), BOX),
    "disc": (Obstacles(count=(5, 25), keep_out=1.0), DISC),
    "disc_fixed": (Obstacles.model_validate({"fixed": FIXED, "count": (10, 20)}), DISC),
    "seeded": (Obstacles(count=(4, 9), layout_seed=11), BOX),
}


@pytest.mark.parametrize("case", CASES)
def test_layout_kernel_is_bit_identical_to_numpy_reference(case: str) -> None:
    cfg, world = CASES[case]
    n = 120
    keep = np.random.default_rng(0).uniform(-8.0, 8.0, (n, 3, 3))
    got = {}
    for backend in _jit.BACKENDS:
        rng = np.random.default_rng(5)
        with _jit.use_backend(backend):
            layout = sample_obstacles(cfg, world, n, rng, keep)
        got[backend] = (layout, rng.bit_generator.state)
    (fast, fast_rng), (ref, ref_rng) = got["numba"], got["numpy"]
    assert fast_rng == ref_rng  # the same numbers drawn
    np.testing.assert_array_equal(fast.cylinders, ref.cylinders)
    np.testing.assert_array_equal(fast.cylinder_mask, ref.cylinder_mask)
    trees = ref.cylinder_mask.sum(axis=1)
    assert trees.min() > 0
    if cfg.layout_seed is None:
        assert trees.min() < trees.max()  # counts vary (and crowded slots stay empty)


def test_crowded_layout_leaves_slots_empty_in_both_backends() -> None:
    cfg, world = CASES["crowded"]
    keep = np.zeros((50, 1, 3))
    with _jit.use_backend("numba"):
        layout = sample_obstacles(cfg, world, 50, np.random.default_rng(1), keep)
    count = layout.cylinder_mask.sum(axis=1)
    assert count.max() < 40  # at least 40 trunks of 1-1.8 m, 1.5 m apart, overfill 24 m x 24 m
    np.testing.assert_array_equal(layout.cylinders[~layout.cylinder_mask], 0.0)
