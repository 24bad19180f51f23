"""Target, IMU, altitude, action, position and velocity sensors against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError
from sensor_scene import make_frame, make_scene

from uavspec.sensors import SENSORS
from uavspec.sensors.altitude import Altitude, AltitudeConfig
from uavspec.sensors.imu import Imu, ImuConfig
from uavspec.sensors.position import Position, PositionConfig
from uavspec.sensors.previous_action import PreviousAction, PreviousActionConfig
from uavspec.sensors.target_relative import TargetRelative, TargetRelativeConfig
from uavspec.sensors.velocity_world import VelocityWorld, VelocityWorldConfig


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


@pytest.mark.parametrize("kind", SENSORS.names())
def test_every_sensor_reads_its_declared_width(kind: str) -> None:
    cls = SENSORS.get(kind)
    try:
        config = cls.Config()
    except ValidationError:
        pytest.skip(f"{kind} has required fields")
    sensor = cls(config, make_scene())
    rng = np.random.default_rng(0)
    fr = make_frame(rng.uniform(-5, 5, (6, 3)) + np.array([0, 0, 8]), yaw=rng.uniform(-3, 3, 6),
                    velocity=rng.normal(size=(6, 3)), target=rng.uniform(-9, 9, (6, 3)),
                    action=rng.uniform(-1, 1, (6, 4)), step=np.arange(6))  # fmt: skip
    x = sensor.read(fr)
    assert x.shape == (6, sensor.width) and x.dtype == np.float32
    assert sensor.width == sum(w for _, w in sensor.components())
    assert sensor.null_value().shape == (sensor.width,)
    assert np.all(np.abs(x) <= 1.0 + 1e-6)
    assert sensor.name == kind
