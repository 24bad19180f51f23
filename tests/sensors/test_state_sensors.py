"""Target, IMU, altitude, action, position and velocity sensors against hand-computed values."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from sensor_scene import make_frame, make_scene

from uavspec.sensors import SENSORS
from uavspec.sensors.altitude import Altitude, AltitudeConfig
from uavspec.sensors.imu import Imu, ImuConfig
from uavspec.sensors.position import Position, PositionConfig
from uavspec.sensors.previous_action import PreviousAction, PreviousActionConfig
from uavspec.sensors.target_relative import TargetRelative, TargetRelativeConfig
from uavspec.sensors.velocity_world import VelocityWorld, VelocityWorldConfig
from uavspec.sim._jit import use_backend
from uavspec.sim.types import Frame
from uavspec.sim.zones import ZoneGeometry, ZoneShape


def test_target_relative_heading_frame_and_default_scale() -> None:
    scene = make_scene()  # 40 x 30 box: extent 50 m
    fr = make_frame([[1.0, 2.0, 3.0], [0.0, 0.0, 3.0]], yaw=[np.pi / 2, 0.0],
                    target=[[1.0, 12.0, 3.0], [-80.0, 0.0, 33.0]])  # fmt: skip
    got = TargetRelative(TargetRelativeConfig(), scene).read(fr)
    # env 0: 10 m north while facing north -> 10 m ahead; env 1: clipped, distance capped
    expect = [[0.2, 0.0, 0.0, 0.2], [-1.0, 0.0, 0.6, 1.0]]
    np.testing.assert_allclose(got, expect, atol=1e-7)
    assert got.dtype == np.float32


def test_target_relative_body_frame_and_scale() -> None:
    pitch = np.radians(30.0)  # nose up: a target straight ahead and level appears below the nose
    q = [np.cos(pitch / 2), 0.0, -np.sin(pitch / 2), 0.0]  # rotation about +y by -30 deg
    fr = make_frame([0.0, 0.0, 3.0], attitude=q, target=[10.0, 0.0, 3.0])
    got = TargetRelative(TargetRelativeConfig(frame="body", scale=20.0), make_scene()).read(fr)
    c, s = np.cos(pitch), np.sin(pitch)
    np.testing.assert_allclose(got, [[0.5 * c, 0.0, -0.5 * s, 0.5]], atol=1e-7)
    heading = TargetRelative(TargetRelativeConfig(scale=20.0), make_scene()).read(fr)
    np.testing.assert_allclose(heading, [[0.5, 0.0, 0.0, 0.5]], atol=1e-7)


def test_imu() -> None:
    yaw = np.pi / 2
    fr = make_frame([0.0, 0.0, 3.0], yaw=[yaw], velocity=[0.0, 5.0, -2.0], rates=[0.1, 0.2, np.pi])
    got = Imu(ImuConfig(), make_scene()).read(fr)
    expect = [[0.5, 0.0, -0.2, 0.0, 0.0, 1.0, 0.0, 0.1 / np.pi, 0.2 / np.pi, 1.0]]
    np.testing.assert_allclose(got, expect, atol=1e-7)
    no_yaw = Imu(ImuConfig(include_yaw=False, velocity_scale=5.0, rate_scale=1.0), make_scene())
    assert [n for n, _ in no_yaw.components()] == ["velocity", "roll_pitch", "angular_velocity"]
    np.testing.assert_allclose(
        no_yaw.read(fr), [[1.0, 0.0, -0.4, 0, 0, 0.1, 0.2, np.pi]], atol=1e-6
    )


def test_imu_roll_and_pitch() -> None:
    roll = 0.3
    fr = make_frame([0.0, 0.0, 3.0], attitude=[np.cos(roll / 2), np.sin(roll / 2), 0.0, 0.0])
    got = Imu(ImuConfig(), make_scene()).read(fr)
    np.testing.assert_allclose(got[0, 3:7], [roll / np.pi, 0.0, 0.0, 1.0], atol=1e-7)


def test_altitude() -> None:
    fr = make_frame([[0.0, 0.0, 1.0], [0.0, 0.0, 16.0], [0.0, 0.0, 31.0]])
    got = Altitude(AltitudeConfig(), make_scene()).read(fr)
    np.testing.assert_allclose(got, [[0.0], [0.5], [1.0]])


def test_previous_action() -> None:
    action = [[0.1, -0.2, 0.3, 1.0], [0.0, 0.0, 0.0, -1.0]]
    fr = make_frame([[0.0, 0.0, 3.0]] * 2, action=action)
    sensor = PreviousAction(PreviousActionConfig(), make_scene())
    assert sensor.components() == [("vx", 1), ("vy", 1), ("vz", 1), ("yaw_rate", 1)]
    np.testing.assert_allclose(sensor.read(fr), np.asarray(action, dtype=np.float32))


def test_position_box_and_cylinder() -> None:
    fr = make_frame([[-20.0, 20.0, 1.0], [0.0, 5.0, 16.0], [27.0, 3.0, 31.0]])
    box = Position(PositionConfig(), make_scene()).read(fr)
    np.testing.assert_allclose(box, [[-1, 1, -1], [0, 0, 0], [1.35, -2 / 15, 1]], atol=1e-6)
    disc = Position(PositionConfig(), make_scene("cylinder")).read(fr)  # centre (2, 3), r 25
    np.testing.assert_allclose(disc, [[-0.88, 0.68, -1], [-0.08, 0.08, 0], [1, 0, 1]], atol=1e-6)


def test_velocity_world() -> None:
    fr = make_frame([0.0, 0.0, 3.0], yaw=[1.0], velocity=[4.0, -2.0, 1.0])
    got = VelocityWorld(VelocityWorldConfig(velocity_scale=4.0), make_scene()).read(fr)
    np.testing.assert_allclose(got, [[1.0, -0.5, 0.25]])


# Per sensor kind: the fields a valid config needs (none today), and a variant that sets every
# option away from its default. A new sensor kind fails here until it is listed.
REQUIRED: dict[str, dict[str, object]] = {
    "relative": {"other": "target"},
    "pair_relative": {"between": ("self", "target")},
}
ZONES = ZoneGeometry(
    (
        ZoneShape("square", vertices=((2.0, 2.0), (6.0, 2.0), (6.0, 6.0), (2.0, 6.0))),
        ZoneShape("disc", center=(-3.0, 0.0), radius=2.0),
    )
)
SCENES: dict[str, dict[str, object]] = {"points": {"points": 3}, "zones": {"zones": ZONES}}
"""Scene facts a kind needs (the points sensor: the scenario's point count; the zones sensor:
a planar world's zones)."""
VARIANTS: dict[str, dict[str, object]] = {
    "pair_relative": {
        "between": ("target", "self"),
        "quantities": ["velocity"],
        "position_scale": 2.0,
        "velocity_scale": 0.5,
    },
    "relative": {
        "quantities": ["velocity", "position", "acceleration"],
        "frame": "body",
        "position_scale": 5.0,
        "acceleration_scale": 2.0,
    },
    "acceleration": {"frame": "body", "acceleration_scale": 0.5},
    "game_end": {"scale": 4.0},
    "points": {
        "frame": "body",
        "horizontal": False,
        "position_scale": 3.0,
        "visited_flag": "one_when_visited",
    },
    "altitude": {"name": "alt", "stack": 2},
    "imu": {"velocity_scale": 2.0, "rate_scale": 1.0, "include_yaw": False},
    "position": {"noise_std": 0.1},
    "previous_action": {"dropout": 0.5},
    "rays": {
        "angles_deg": [0, 45, 180],
        "elevations_deg": [0, -60],
        "max_length": 7.0,
        "tags": ["obstacle", "boundary"],
        "cast_radius": 0.3,
        "frame": "body",
    },
    "target_relative": {"frame": "body", "scale": 4.0},
    "time_fraction": {"stack": 3},
    "velocity_world": {"velocity_scale": 0.5},
    "zones": {"nearest": 2, "frame": "world", "distance_scale": 3.0, "zones": ["disc", "square"]},
}


def _frames(n: int = 8) -> list[Frame]:
    """A frame of ordinary flight and one far beyond it (1 km/s, outside the world, tumbling)."""
    rng = np.random.default_rng(0)
    ordinary = make_frame(rng.uniform(-5, 5, (n, 3)) + np.array([0, 0, 8]), yaw=rng.uniform(-3, 3, n),
                          velocity=rng.normal(size=(n, 3)), target=rng.uniform(-9, 9, (n, 3)),
                          action=rng.uniform(-1, 1, (n, 4)), step=np.arange(n),
                          acceleration=rng.normal(size=(n, 3)))  # fmt: skip
    q = rng.normal(size=(n, 4))
    extreme = make_frame(rng.uniform(-1e3, 1e3, (n, 3)), attitude=q / np.linalg.norm(q, axis=1, keepdims=True),
                         velocity=rng.uniform(-1e3, 1e3, (n, 3)), rates=rng.uniform(-1e2, 1e2, (n, 3)),
                         target=rng.uniform(-1e3, 1e3, (n, 3)), action=rng.uniform(-1, 1, (n, 4)),
                         step=np.full(n, 100), acceleration=rng.uniform(-1e3, 1e3, (n, 3)))  # fmt: skip
    return [ordinary, extreme]


@pytest.mark.parametrize("variant", ["default", "variant"])
@pytest.mark.parametrize("kind", SENSORS.names())
def test_every_sensor_reads_its_declared_width_within_its_bounds(kind: str, variant: str) -> None:
    assert kind in VARIANTS, f"add a valid config of the new sensor kind {kind!r} to VARIANTS"
    fields = {"kind": kind, **REQUIRED.get(kind, {})}
    if variant == "variant":
        fields.update(VARIANTS[kind])
    config = SENSORS.get(kind).Config.model_validate(fields)
    sensor = SENSORS.get(kind)(config, replace(make_scene(), **SCENES.get(kind, {})))
    low, high = sensor.bounds()
    assert low.shape == high.shape == (sensor.width,)
    assert np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(low < high)
    assert np.all((low <= sensor.null_value()) & (sensor.null_value() <= high))
    for backend in ("numpy", "numba"):
        with use_backend(backend):
            for fr in _frames():
                x = sensor.read(fr)
                assert x.shape == (8, sensor.width) and x.dtype == np.float32
                assert np.all((low <= x) & (x <= high)), f"{kind} ({backend}) leaves its bounds"
    if variant == "default":  # ordinary flight reads within [-1, 1] at the default scales
        assert np.all(np.abs(sensor.read(_frames()[0])) <= 1.0 + 1e-6)
    assert sensor.width == sum(w for _, w in sensor.components())
    assert sensor.null_value().shape == (sensor.width,)
    assert sensor.name == fields.get("name", kind)
