"""Spawn distributions stay in their regions and cover them as documented."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim.spawn import sample_spawn
from uavspec.spec.scenario import (
    AnnulusSpawn,
    FixedSpawn,
    PerimeterSpawn,
    UniformBoxSpawn,
    World,
)

BOX = World(x=(-30.0, 10.0), y=(-5.0, 15.0), ground=2.0)
DISC = World(shape="cylinder", center=(3.0, -4.0), radius=20.0, ground=-1.0)


def test_fixed() -> None:
    got = sample_spawn(FixedSpawn(position=(1.0, 2.0, 3.0)), BOX, 4, np.random.default_rng(0))
    np.testing.assert_array_equal(got, np.tile([1.0, 2.0, 3.0], (4, 1)))


def test_uniform_box_is_absolute_and_covers_the_box() -> None:
    dist = UniformBoxSpawn(low=(-1.0, 2.0, 5.0), high=(3.0, 2.0, 9.0))
    got = sample_spawn(dist, BOX, 5000, np.random.default_rng(1))
    assert np.all(got >= [-1.0, 2.0, 5.0]) and np.all(got <= [3.0, 2.0, 9.0])
    np.testing.assert_allclose(got.mean(axis=0), [1.0, 2.0, 7.0], atol=0.06)


def test_annulus_radius_area_uniform_and_height_above_ground() -> None:
    dist = AnnulusSpawn(center=(4.0, -2.0), radius=(5.0, 10.0), height=(1.0, 3.0))
    got = sample_spawn(dist, BOX, 20000, np.random.default_rng(2))
    rho = np.hypot(got[:, 0] - 4.0, got[:, 1] + 2.0)
    assert np.all((rho >= 5.0) & (rho <= 10.0))
    assert np.all((got[:, 2] >= 3.0) & (got[:, 2] <= 5.0))
    # area-uniform: P(rho <= 7.5) = (7.5^2 - 25) / (100 - 25)
    np.testing.assert_allclose((rho <= 7.5).mean(), (56.25 - 25.0) / 75.0, atol=0.015)


def test_perimeter_box_on_the_shrunk_boundary_uniform_by_length() -> None:
    dist = PerimeterSpawn(margin=2.0, height=(4.0, 4.0))
    got = sample_spawn(dist, BOX, 40000, np.random.default_rng(3))
    x, y = got[:, 0], got[:, 1]
    x0, x1, y0, y1 = -28.0, 8.0, -3.0, 13.0
    on_x = np.isclose(x, x0) | np.isclose(x, x1)
    on_y = np.isclose(y, y0) | np.isclose(y, y1)
    assert np.all(on_x | on_y)
    assert np.all((x >= x0) & (x <= x1) & (y >= y0) & (y <= y1))
    np.testing.assert_array_equal(got[:, 2], 6.0)
    # side lengths 36 and 16: the four sides get 36, 16, 36, 16 parts of 104
    frac = [np.isclose(y, y0).mean(), np.isclose(x, x1).mean(), np.isclose(y, y1).mean(),
            np.isclose(x, x0).mean()]  # fmt: skip
    np.testing.assert_allclose(frac, np.array([36, 16, 36, 16]) / 104, atol=0.01)


def test_perimeter_cylinder_on_the_circle() -> None:
    dist = PerimeterSpawn(margin=1.5, height=(0.5, 2.5))
    got = sample_spawn(dist, DISC, 10000, np.random.default_rng(4))
    np.testing.assert_allclose(np.hypot(got[:, 0] - 3.0, got[:, 1] + 4.0), 18.5)
    assert np.all((got[:, 2] >= -0.5) & (got[:, 2] <= 1.5))
    phi = np.arctan2(got[:, 1] + 4.0, got[:, 0] - 3.0)
    np.testing.assert_allclose(np.histogram(phi, bins=4, range=(-np.pi, np.pi))[0] / 10000,
                               0.25, atol=0.02)  # fmt: skip


def test_perimeter_margin_too_large() -> None:
    with pytest.raises(ValueError, match="margin"):
        sample_spawn(
            PerimeterSpawn(margin=11.0, height=(1.0, 1.0)), BOX, 2, np.random.default_rng()
        )


@pytest.mark.parametrize(
    "dist",
    [
        UniformBoxSpawn(low=(0.0, 0.0, 1.0), high=(1.0, 1.0, 2.0)),
        AnnulusSpawn(radius=(1.0, 2.0), height=(1.0, 2.0)),
        PerimeterSpawn(height=(1.0, 2.0)),
    ],
)
def test_deterministic_per_seed(dist) -> None:
    a = sample_spawn(dist, BOX, 7, np.random.default_rng(9))
    b = sample_spawn(dist, BOX, 7, np.random.default_rng(9))
    np.testing.assert_array_equal(a, b)
    assert a.shape == (7, 3) and len(np.unique(a[:, 2])) == 7
