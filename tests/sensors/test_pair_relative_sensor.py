"""The pair_relative sensor (two named bodies, neither needing to be the observer) against
hand-computed values (in a game: tests/envs/test_chen2024_game.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from sensor_scene import make_frame, make_scene

from uavspec.sensors.base import PHYSICAL_LIMIT
from uavspec.sensors.pair_relative import PairRelative, PairRelativeConfig
from uavspec.sim.types import BodyState


def _body(position, velocity) -> BodyState:
    return make_frame(position, velocity=velocity).body


def _sensor(**fields) -> PairRelative:
    return PairRelative(PairRelativeConfig(**fields), make_scene())  # 40 x 30 box: extent 50 m


def test_an_agent_relative_to_another_and_to_the_target() -> None:
    # the observer at (1, 2, 3) flying (0, 1, 0) facing north; it is neither body
    fr = make_frame([1.0, 2.0, 3.0], yaw=[np.pi / 2], velocity=[0.0, 1.0, 0.0],
                    target=[0.0, 0.0, 5.0])  # fmt: skip
    others = {"attacker": _body([10.0, 0.0, 4.0], [2.0, 0.0, 0.0]),
              "defender": _body([6.0, 3.0, 2.0], [0.0, -1.0, 1.0])}  # fmt: skip
    fr = replace(fr, others=others)
    pair = _sensor(between=("attacker", "defender"), position_scale=10.0, velocity_scale=2.0)
    assert pair.components() == [("position", 3), ("velocity", 3)] and pair.width == 6
    # d = (6, 3, 2) - (10, 0, 4) = (-4, 3, -2); u = (0, -1, 1) - (2, 0, 0) = (-2, -1, 1)
    # world frame whatever the observer's heading
    np.testing.assert_allclose(pair.read(fr), [[-0.4, 0.3, -0.2, -1.0, -0.5, 0.5]], atol=1e-7)
    flag = _sensor(between=("target", "attacker"), quantities=["position"], position_scale=5.0)
    # d = (10, 0, 4) - (0, 0, 5) = (10, 0, -1); the target is at rest
    np.testing.assert_allclose(flag.read(fr), [[2.0, 0.0, -0.2]], atol=1e-7)
    speed = _sensor(between=("target", "attacker"), quantities=["velocity"], velocity_scale=4.0)
    np.testing.assert_allclose(speed.read(fr), [[0.5, 0.0, 0.0]], atol=1e-7)
    own = _sensor(between=("self", "defender"), quantities=["velocity", "position"])
    # u = (0, -1, 1) - (0, 1, 0) = (0, -2, 1) / 10; d = (5, 1, -1) / 50 (the default scales)
    np.testing.assert_allclose(own.read(fr), [[0.0, -0.2, 0.1, 0.1, 0.02, -0.02]], atol=1e-7)
    assert own.read(fr).dtype == np.float32


def test_readings_are_clipped_to_the_physical_limit() -> None:
    fr = make_frame([[0.0, 0.0, 3.0]] * 2, velocity=[[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]],
                    target=[[300.0, -1.0, 3.0], [1.0, 1.0, 3.0]])  # fmt: skip
    got = _sensor(between=("self", "target"), position_scale=10.0).read(fr)
    L = PHYSICAL_LIMIT
    np.testing.assert_allclose(got, [[L, -0.1, 0.0, 0.0, 0.0, 0.0],
                                     [0.1, 0.1, 0.0, -L, 0.0, 0.0]], atol=1e-7)  # fmt: skip
    low, high = _sensor(between=("self", "target")).bounds()
    assert low.tolist() == [-L] * 6 and high.tolist() == [L] * 6


def test_a_body_the_frame_does_not_hold_is_an_error() -> None:
    with pytest.raises(ValueError, match="pair_relative sensor 'pair_relative' reads body 'b'"):
        _sensor(between=("b", "target")).read(make_frame([0.0, 0.0, 3.0]))
