"""The relative sensor (another agent, or the target) against hand-computed values."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from sensor_scene import make_frame, make_scene

from uavspec.sensors.relative import Relative, RelativeConfig
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState


def _other(position, velocity) -> BodyState:
    p = np.asarray(position, float).reshape(-1, 3)
    n = len(p)
    return BodyState(p, np.asarray(velocity, float).reshape(n, 3), quat_from_yaw(np.zeros(n)),
                     np.zeros((n, 3)))  # fmt: skip


def _sensor(**fields) -> Relative:
    return Relative(RelativeConfig(**fields), make_scene())  # 40 x 30 box: extent 50 m


def test_heading_and_world_frames_of_another_agent() -> None:
    # facing north, the other 10 m north (straight ahead) and moving 2 m/s east relative
    fr = make_frame([1.0, 2.0, 3.0], yaw=[np.pi / 2], velocity=[0.0, 1.0, 0.0])
    fr = replace(fr, others={"b": _other([1.0, 12.0, 3.0], [2.0, 1.0, 0.0])})
    both = ["position", "velocity"]
    heading = _sensor(other="b", quantities=both, velocity_scale=2.0)
    assert [c for c, _ in heading.components()] == ["offset", "distance", "velocity"]
    # heading frame: north is ahead (+x), east is to the right (-y)
    np.testing.assert_allclose(heading.read(fr), [[0.2, 0.0, 0.0, 0.2, 0.0, -1.0, 0.0]], atol=1e-7)
    world = _sensor(other="b", quantities=both, frame="world", velocity_scale=2.0)
    np.testing.assert_allclose(world.read(fr), [[0.0, 0.2, 0.0, 0.2, 1.0, 0.0, 0.0]], atol=1e-7)
    velocity_only = _sensor(other="b", quantities=["velocity"], frame="world", velocity_scale=2.0)
    np.testing.assert_allclose(velocity_only.read(fr), [[1.0, 0.0, 0.0]], atol=1e-7)


def test_body_frame_scale_and_clipping() -> None:
    pitch = np.radians(30.0)  # nose up: a body ahead and level appears below the nose
    q = [np.cos(pitch / 2), 0.0, -np.sin(pitch / 2), 0.0]
    fr = make_frame([[0.0, 0.0, 3.0], [0.0, 0.0, 3.0]], attitude=[q, q])
    fr = replace(fr, others={"b": _other([[10.0, 0.0, 3.0], [0.0, 300.0, 3.0]], np.zeros((2, 3)))})
    got = _sensor(other="b", frame="body", position_scale=20.0).read(fr)
    c, s = np.cos(pitch), np.sin(pitch)
    np.testing.assert_allclose(got[0], [0.5 * c, 0.0, -0.5 * s, 0.5], atol=1e-7)
    np.testing.assert_allclose(got[1], [0.0, 1.0, 0.0, 1.0], atol=1e-7)  # clipped, capped
    assert got.dtype == np.float32


def test_the_target_is_at_rest() -> None:
    fr = make_frame([0.0, 0.0, 3.0], velocity=[3.0, 0.0, 0.0], target=[0.0, -5.0, 3.0])
    got = _sensor(other="target", quantities=["position", "velocity"], frame="world",
                  position_scale=10.0, velocity_scale=6.0).read(fr)  # fmt: skip
    np.testing.assert_allclose(got, [[0.0, -0.5, 0.0, 0.5, -0.5, 0.0, 0.0]], atol=1e-7)


def test_an_agent_the_frame_does_not_hold_is_an_error() -> None:
    with pytest.raises(ValueError, match="reads agent 'b'"):
        _sensor(other="b").read(make_frame([0.0, 0.0, 3.0]))


def test_relative_and_own_accelerations_in_the_heading_frame() -> None:
    from uavspec.sensors.acceleration import Acceleration, AccelerationConfig

    # facing north, accelerating 1 m/s^2 north; the other accelerates 3 m/s^2 east
    fr = make_frame([0.0, 0.0, 3.0], yaw=[np.pi / 2], acceleration=[0.0, 1.0, 0.0])
    other = replace(_other([0.0, 10.0, 3.0], [0.0, 0.0, 0.0]), acceleration=np.array([[3.0, 0, 0]]))
    fr = replace(fr, others={"b": other})
    sensor = _sensor(other="b", quantities=["acceleration"], acceleration_scale=2.0)
    assert [c for c, _ in sensor.components()] == ["acceleration"]
    # w = (3, -1, 0) world; heading frame (north ahead): (-1 ahead, -3 left) / 2
    np.testing.assert_allclose(sensor.read(fr), [[-0.5, -1.5, 0.0]], atol=1e-7)
    own = Acceleration(AccelerationConfig(frame="heading", acceleration_scale=2.0), make_scene())
    np.testing.assert_allclose(own.read(fr), [[0.5, 0.0, 0.0]], atol=1e-7)
    world = Acceleration(AccelerationConfig(), make_scene())
    np.testing.assert_allclose(world.read(fr), [[0.0, 0.1, 0.0]], atol=1e-7)
