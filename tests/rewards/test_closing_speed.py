"""closing_speed against hand-computed steps: towards another agent, away, and the target."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.rewards.closing_speed import ClosingSpeed, ClosingSpeedConfig
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, Events, Frame, ObstacleArrays, SceneInfo, Transition

SCENE = SceneInfo("box", (-20.0, 20.0), (-20.0, 20.0), (0.0, 0.0), 20.0, 0.0, 10.0, 1.0, 1.0,
                  0.25, ("vx", "vy", "vz", "yaw_rate"), 0.1, 100)  # fmt: skip


def _body(p: list[list[float]]) -> BodyState:
    n = len(p)
    return BodyState(np.asarray(p, float), np.zeros((n, 3)), quat_from_yaw(np.zeros(n)),
                     np.zeros((n, 3)))  # fmt: skip


def _frame(me: list[list[float]], other: list[list[float]], target=None) -> Frame:
    n = len(me)
    tgt = np.zeros((n, 3)) if target is None else np.asarray(target, float)
    return Frame(_body(me), tgt, ObstacleArrays.empty(n), np.zeros((n, 4)),
                 np.ones(n, np.int64), others={"b": _body(other)})  # fmt: skip


def _events(n: int) -> Events:
    f = np.zeros(n, bool)
    return Events(f, f, f, f, f, f)


def test_closing_on_and_falling_back_from_another_agent() -> None:
    before = _frame([[0, 0, 2], [0, 0, 2]], [[10, 0, 2], [10, 0, 2]])
    # env 0 closes 0.5 m in one decision (0.1 s at 10 m/s: 1 m is full reward); env 1 falls
    # back 3 m (clipped to -1)
    after = _frame([[1, 0, 2], [-1, 0, 2]], [[10.5, 0, 2], [12, 0, 2]])
    term = ClosingSpeed(ClosingSpeedConfig(other="b", max_speed=10.0), SCENE)
    got = term(Transition(before, after, _events(2), 0.1, 100))
    np.testing.assert_allclose(got, [0.5, -1.0])


def test_the_target_by_default() -> None:
    target = [[0, 5, 2]]
    before, after = (
        _frame([[0, 0, 2]], [[0, 0, 0]], target),
        _frame([[0, 2, 2]], [[0, 0, 0]], target),
    )
    got = ClosingSpeed(ClosingSpeedConfig(max_speed=40.0), SCENE)(
        Transition(before, after, _events(1), 0.1, 100)
    )
    np.testing.assert_allclose(got, [0.5])  # 2 m closed of 4 m (40 m/s x 0.1 s)


def test_an_agent_the_frame_does_not_hold_is_an_error() -> None:
    fr = _frame([[0, 0, 2]], [[1, 0, 2]])
    term = ClosingSpeed(ClosingSpeedConfig(other="c"), SCENE)
    with pytest.raises(ValueError, match="reads agent 'c'"):
        term(Transition(fr, fr, _events(1), 0.1, 100))
