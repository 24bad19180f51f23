"""The ray sensor: fan geometry, per-ray encoding, frames, null value."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError
from sensor_scene import cylinders, make_frame, make_scene

from uavspec.sensors.rays import Rays, RaysConfig
from uavspec.sim import _jit
from uavspec.sim.rotation import quat_to_matrix


def test_width_and_component_names_match_ml_agents_layout() -> None:
    cfg = RaysConfig(rays_per_direction=4, max_ray_degrees=80, elevations_deg=[0, -30, -60])
    sensor = Rays(cfg, make_scene())
    assert sensor.width == 135
    assert cfg.azimuths_deg == [0.0, -20.0, 20.0, -40.0, 40.0, -60.0, 60.0, -80.0, 80.0]
    names = [n for n, _ in sensor.components()]
    assert names[:3] == ["el+0.az+0", "el+0.az-20", "el+0.az+20"]
    assert names[9 + 2] == "el-30.az+20"
    assert {w for _, w in sensor.components()} == {5}
    np.testing.assert_array_equal(sensor.null_value()[:10], [0, 0, 0, 1, 1, 0, 0, 0, 1, 1])


def test_config_rules() -> None:
    with pytest.raises(ValidationError, match="not both"):
        RaysConfig(angles_deg=[0.0, 30.0], rays_per_direction=2)
    with pytest.raises(ValidationError, match="unique"):
        RaysConfig(tags=["ground", "ground"])
    with pytest.raises(ValidationError):
        RaysConfig(tags=["tree"])
    assert RaysConfig(angles_deg=[10.0, -5.0]).azimuths_deg == [10.0, -5.0]


def test_encoding_ground_obstacle_target_and_miss() -> None:
    scene = make_scene()  # ground at z = 1
    cfg = RaysConfig(angles_deg=[0.0, 90.0, 180.0, -90.0], elevations_deg=[0.0, -30.0],
                     max_length=10.0)  # fmt: skip
    obs = cylinders([(6.0, 0.0, 1.0, 10.0)])  # 5 m ahead of the surface
    fr = make_frame([0.0, 0.0, 3.0], target=[0.0, 4.0, 3.0], obstacles=obs)
    got = Rays(cfg, scene).read(fr).reshape(8, 5)
    assert got.dtype == np.float32
    ground = 2.0 / np.sin(np.radians(30.0)) / 10.0  # 2 m above ground at -30 deg: 4 m
    expect = np.array([
        [0, 1, 0, 0, 0.5],          # forward: trunk at 5 m
        [0, 0, 1, 0, 0.25],         # left: target sphere surface at 4 - 1.5 = 2.5 m
        [0, 0, 0, 1, 1.0],          # back: nothing within 10 m
        [0, 0, 0, 1, 1.0],          # right: nothing
        [1, 0, 0, 0, ground],       # forward-down: ground at 4 m before the trunk
        [1, 0, 0, 0, ground],       # left-down: passes 4 sin 30 = 2 m > 1.5 m from the target
        [1, 0, 0, 0, ground],
        [1, 0, 0, 0, ground],
    ], dtype=np.float32)  # fmt: skip
    np.testing.assert_allclose(got, expect, rtol=1e-6)


def test_undetectable_hits_block_and_read_as_misses() -> None:
    cfg = RaysConfig(angles_deg=[0.0], tags=["target"], max_length=20.0)
    obs = cylinders([(5.0, 0.0, 1.0, 10.0)])
    fr = make_frame([0.0, 0.0, 3.0], target=[10.0, 0.0, 3.0], obstacles=obs)
    np.testing.assert_array_equal(Rays(cfg, make_scene()).read(fr), [[0, 1, 1]])
    fr = make_frame([0.0, 0.0, 3.0], target=[10.0, 0.0, 3.0])
    np.testing.assert_allclose(Rays(cfg, make_scene()).read(fr), [[1, 0, 8.5 / 20]])


def test_boundary_only_when_listed() -> None:
    scene = make_scene()  # box x in [-20, 20], ceiling at z = 31
    fr = make_frame([10.0, 0.0, 3.0])
    seen = Rays(RaysConfig(angles_deg=[0.0], tags=["obstacle", "boundary"], max_length=20.0), scene)
    np.testing.assert_allclose(seen.read(fr), [[0, 1, 0, 0.5]])
    blind = Rays(RaysConfig(angles_deg=[0.0], tags=["obstacle"], max_length=20.0), scene)
    np.testing.assert_allclose(blind.read(fr), [[0, 1, 1]])


def test_heading_frame_turns_with_yaw_only_and_body_frame_with_attitude() -> None:
    scene = make_scene()
    roll = 0.4  # roll about x, then yaw 90 deg
    q_roll = np.array([np.cos(roll / 2), np.sin(roll / 2), 0.0, 0.0])
    q_yaw = np.array([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])
    w1, x1, y1, z1 = q_yaw
    w2, x2, y2, z2 = q_roll
    q = np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )
    fr = make_frame([0.0, 0.0, 3.0], attitude=q)
    cfg = dict(angles_deg=[0.0, 90.0], elevations_deg=[0.0, -45.0])
    heading = Rays(RaysConfig(**cfg), scene).directions(fr)[0]
    s = np.sqrt(0.5)
    np.testing.assert_allclose(
        heading, [[0, 1, 0], [-1, 0, 0], [0, s, -s], [-s, 0, -s]], atol=1e-12
    )
    body = Rays(RaysConfig(frame="body", **cfg), scene).directions(fr)[0]
    local = np.array([[1, 0, 0], [0, 1, 0], [s, 0, -s], [0, s, -s]])
    np.testing.assert_allclose(body, local @ quat_to_matrix(q[None])[0].T, atol=1e-12)


def test_batched_envs_read_their_own_scene() -> None:
    n = 3
    obs = cylinders([(6.0, 0.0, 1.0, 10.0)], n=n)
    fr = make_frame(np.array([[0.0, 0.0, 3.0], [1.0, 0.0, 3.0], [0.0, 0.0, 3.0]]),
                    yaw=[0.0, 0.0, np.pi], obstacles=obs)  # fmt: skip
    got = Rays(RaysConfig(angles_deg=[0.0], max_length=10.0), make_scene()).read(fr)
    np.testing.assert_allclose(got, [[0, 1, 0, 0, 0.5], [0, 1, 0, 0, 0.4], [0, 0, 0, 1, 1]])


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_sphere_cast_grows_every_solid_by_its_radius(backend: str) -> None:
    with _jit.use_backend(backend):
        _check_sphere_cast()


def _check_sphere_cast() -> None:
    scene = make_scene()  # ground at z = 1, box x in [-20, 20], ceiling at z = 31
    cfg = RaysConfig(angles_deg=[0.0, 90.0], elevations_deg=[0.0, -90.0], max_length=20.0,
                     tags=["ground", "obstacle", "target", "boundary"], cast_radius=0.5)  # fmt: skip
    obs = cylinders([(6.0, 0.0, 1.0, 10.0)])
    fr = make_frame([0.0, 0.0, 3.0], target=[0.0, 8.0, 3.0], obstacles=obs)
    got = Rays(cfg, scene).read(fr).reshape(4, 6)
    np.testing.assert_allclose(got[0], [0, 1, 0, 0, 0, 4.5 / 20], rtol=1e-6)  # trunk 5 - 0.5
    np.testing.assert_allclose(got[1], [0, 0, 1, 0, 0, 6.0 / 20], rtol=1e-6)  # 8 - 1.5 - 0.5
    np.testing.assert_allclose(got[2], [1, 0, 0, 0, 0, 1.5 / 20], rtol=1e-6)  # 2 m up - 0.5
    np.testing.assert_allclose(got[3], [1, 0, 0, 0, 0, 1.5 / 20], rtol=1e-6)
    wall = Rays(cfg.model_copy(update={"elevations_deg": [0.0]}), scene)
    fr = make_frame([10.0, 0.0, 3.0])
    np.testing.assert_allclose(wall.read(fr)[0, :6], [0, 0, 0, 1, 0, 9.5 / 20], rtol=1e-6)


def test_sphere_cast_sees_a_thin_trunk_between_two_rays() -> None:
    scene = make_scene()
    trunk = cylinders([(10.0, 0.0, 0.3, 10.0)])  # on the bisector of rays at +-10 deg
    fr = make_frame([0.0, 0.0, 5.0], obstacles=trunk)  # 4 m above the ground: the ball clears it
    thin = Rays(RaysConfig(angles_deg=[-10.0, 10.0], max_length=20.0), scene).read(fr)
    assert thin.reshape(2, 5)[:, 1].tolist() == [0.0, 0.0]  # 10 sin 10 deg = 1.7 m > 0.3 m
    cfg = RaysConfig(angles_deg=[-10.0, 10.0], max_length=20.0, cast_radius=2.0)
    ball = Rays(cfg, scene).read(fr).reshape(2, 5)
    assert ball[:, 1].tolist() == [1.0, 1.0]
    assert np.all(ball[:, 4] < (10.0 - 0.3) / 20.0)


def test_cast_radius_zero_reads_as_plain_rays() -> None:
    scene = make_scene()
    obs = cylinders([(6.0, 1.0, 1.0, 10.0), (3.0, -4.0, 0.5, 2.0)])
    fr = make_frame([0.0, 0.0, 3.0], target=[5.0, 5.0, 4.0], obstacles=obs, yaw=[0.3])
    plain = RaysConfig(rays_per_direction=4, elevations_deg=[0.0, -30.0])
    zero = plain.model_copy(update={"cast_radius": 0.0})
    np.testing.assert_array_equal(Rays(plain, scene).read(fr), Rays(zero, scene).read(fr))
    with pytest.raises(ValidationError):
        RaysConfig(cast_radius=-0.1)


def _with_agents(frame, **positions):
    """``frame`` of a game: itself (``me``) and other agents at ``positions`` (N, 3)."""
    from dataclasses import replace

    others = {"me": frame.body}
    for name, p in positions.items():
        others[name] = make_frame(p).body
    return replace(frame, others=others)


AGENT_TAGS = ["ground", "obstacle", "agent"]


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_ray_at_another_agent_reads_its_sphere_with_tag_agent(backend: str) -> None:
    """Straight at an agent d = 6 m ahead: d - r = 5.7 m; the agent itself is not seen."""
    cfg = RaysConfig(angles_deg=[0.0, 90.0, 180.0], tags=AGENT_TAGS, max_length=10.0)
    fr = _with_agents(make_frame([0.0, 0.0, 3.0]), b=[6.0, 0.0, 3.0], c=[0.0, 0.0, 20.0])
    with _jit.use_backend(backend):
        got = Rays(cfg, make_scene()).read(fr).reshape(3, 5)
    expect = np.array([
        [0, 0, 1, 0, 0.57],  # forward: agent b's surface at 6 - 0.3 m
        [0, 0, 0, 1, 1.0],   # left: nothing (c is far above)
        [0, 0, 0, 1, 1.0],   # back: nothing
    ], dtype=np.float32)  # fmt: skip
    np.testing.assert_allclose(got, expect, rtol=1e-6)


def test_the_nearest_of_agents_and_scene_wins_and_the_cast_radius_grows_agents() -> None:
    obs = cylinders([(4.0, 0.0, 0.5, 10.0)], n=2)  # trunk surface 3.5 m ahead
    fr = _with_agents(make_frame([[0.0, 0.0, 3.0], [0.0, 0.0, 3.0]], obstacles=obs),
                      b=[[6.0, 0.0, 3.0], [2.0, 0.0, 3.0]])  # fmt: skip
    cfg = RaysConfig(angles_deg=[0.0], tags=AGENT_TAGS, max_length=10.0, agent_radius=0.5)
    got = Rays(cfg, make_scene()).read(fr).reshape(2, 5)
    # env 0: the trunk hides b (3.5 m < 5.5 m); env 1: b in front of it at 1.5 m
    np.testing.assert_allclose(got, [[0, 1, 0, 0, 0.35], [0, 0, 1, 0, 0.15]], rtol=1e-6)
    wide = RaysConfig(angles_deg=[0.0], tags=AGENT_TAGS, max_length=10.0, agent_radius=0.5,
                      cast_radius=0.25)  # fmt: skip
    got = Rays(wide, make_scene()).read(fr).reshape(2, 5)
    np.testing.assert_allclose(got[:, 4], [0.325, 0.125], rtol=1e-6)  # both grown by 0.25 m


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_without_other_agents_the_agent_tag_changes_nothing(backend: str) -> None:
    """A one-agent frame reads bit for bit as without the tag, the agent channel at 0; an
    agent not listed in ``tags`` is not seen."""
    obs = cylinders([(6.0, 0.0, 1.0, 10.0)])
    fr = make_frame([0.0, 0.0, 3.0], yaw=[0.3], obstacles=obs)
    scene = make_scene()
    fan = {"rays_per_direction": 3, "elevations_deg": [0.0, -30.0], "max_length": 10.0}
    with _jit.use_backend(backend):
        plain = Rays(RaysConfig(tags=["ground", "obstacle"], **fan), scene).read(fr)
        tagged = Rays(RaysConfig(tags=AGENT_TAGS, **fan), scene).read(fr).reshape(-1, 5)
        blind = Rays(RaysConfig(tags=["ground", "obstacle"], **fan), scene).read(
            _with_agents(fr, b=[2.0, 0.6, 3.0])
        )
    np.testing.assert_array_equal(np.delete(tagged, 2, axis=1).reshape(1, -1), plain)
    assert not tagged[:, 2].any()
    np.testing.assert_array_equal(blind, plain)
