"""zone_penalty: known answers inside, in the margin band and outside, zone by zone."""

from __future__ import annotations

import numpy as np
from test_reward_terms import build, make_events, make_frame, make_scene

from uavspec.sim.types import Transition
from uavspec.sim.zones import ZoneGeometry, ZoneShape

ZONES = ZoneGeometry(
    (
        ZoneShape("square", vertices=((0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0))),
        ZoneShape("sam", center=(30.0, 0.0), radius=5.0),
    )
)
SCENE = make_scene(world_shape="planar", zones=ZONES)
# inside the square; 2 m east of it; 4 m west of the disc's edge; far; inside the disc
POSITIONS = [[5.0, 5.0, 3.0], [12.0, 5.0, 3.0], [21.0, 0.0, 3.0], [-40.0, 40.0, 3.0],
             [31.0, 0.0, 3.0]]  # fmt: skip


def _transition(positions: list[list[float]]) -> Transition:
    n = len(positions)
    after = make_frame(positions)
    return Transition(make_frame([[0.0, 50.0, 3.0]] * n), after, make_events(n), 0.1, 100)


def test_inside_any_zone_is_minus_one_without_a_margin() -> None:
    term = build("zone_penalty", SCENE)
    np.testing.assert_array_equal(term(_transition(POSITIONS)), [-1, 0, 0, 0, -1])


def test_the_margin_ramps_linearly_up_to_the_boundary() -> None:
    term = build("zone_penalty", SCENE, margin=8.0)
    expected = [-1.0, -(1 - 2 / 8), -(1 - 4 / 8), 0.0, -1.0]
    np.testing.assert_allclose(term(_transition(POSITIONS)), expected)


def test_only_the_zones_named() -> None:
    term = build("zone_penalty", SCENE, zones=["sam"], margin=8.0)
    np.testing.assert_allclose(term(_transition(POSITIONS)), [0.0, 0.0, -0.5, 0.0, -1.0])


def test_a_scene_without_zones_pays_nothing() -> None:
    # (a spec without zones is refused at load time: tests/spec/broken/zone_penalty_no_zones.yaml)
    term = build("zone_penalty", make_scene())
    np.testing.assert_array_equal(term(_transition(POSITIONS)), np.zeros(5))
