"""The zones sensor: known readings (nearest first, heading frame, inside flag)."""

from __future__ import annotations

import numpy as np
from sensor_scene import make_frame, make_scene

from uavspec.sensors.zones import Zones, ZonesConfig
from uavspec.sim.zones import ZoneGeometry, ZoneShape

ZONES = ZoneGeometry(
    (
        ZoneShape("square", vertices=((0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0))),
        ZoneShape("sam", center=(30.0, 0.0), radius=5.0),
    )
)
SCENE = make_scene("planar", zones=ZONES)


def _read(position: list[float], yaw: float = 0.0, **fields: object) -> np.ndarray:
    sensor = Zones(ZonesConfig(distance_scale=10.0, **fields), SCENE)
    return sensor.read(make_frame([position], yaw=[yaw]))[0]


def test_nearest_first_with_offsets_to_the_boundary_in_the_world_frame() -> None:
    # 2 m east of the square's corner (10, 0), 13 m west of the disc's edge
    x = _read([12.0, 0.0, 3.0], nearest=2, frame="world")
    np.testing.assert_allclose(x, [-0.2, 0.0, 0.0, 1.3, 0.0, 0.0], atol=1e-6)


def test_heading_frame_turns_the_offset_and_inside_points_to_the_way_out() -> None:
    # inside the square, 1 m from its north edge, heading north (90 deg): the way out is ahead
    x = _read([5.0, 9.0, 3.0], yaw=np.pi / 2, frame="heading")
    np.testing.assert_allclose(x, [0.1, 0.0, 1.0], atol=1e-6)


def test_zones_not_named_are_not_seen() -> None:
    x = _read([12.0, 0.0, 3.0], zones=["sam"], frame="world")
    np.testing.assert_allclose(x, [1.3, 0.0, 0.0], atol=1e-6)


def test_layout_names_say_the_offsets_are_horizontal() -> None:
    sensor = Zones(ZonesConfig(nearest=2), SCENE)
    assert sensor.components() == [
        ("zone0.offset_xy", 2), ("zone0.inside", 1), ("zone1.offset_xy", 2), ("zone1.inside", 1)
    ]  # fmt: skip


def test_zones_beyond_those_it_sees_read_zero() -> None:
    # (a spec asking for more is refused at load time: tests/spec/broken/zones_nearest.yaml)
    sensor = Zones(ZonesConfig(nearest=3, frame="world", distance_scale=10.0), SCENE)
    x = sensor.read(make_frame([[12.0, 0.0, 3.0]]))[0]
    np.testing.assert_allclose(x, [-0.2, 0, 0, 1.3, 0, 0, 0, 0, 0], atol=1e-6)
    empty = Zones(ZonesConfig(), make_scene())
    np.testing.assert_array_equal(empty.read(make_frame([[1.0, 2.0, 3.0]])), [[0, 0, 0]])
