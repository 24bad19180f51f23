"""The terms of Chen et al. 2024's attacker/defender game (Drones 8(8):365) against
hand-computed steps: axis_inverse_exp, axis_closing, elapsed_time, acceleration_magnitude and
axis_distance; the bodies of ``between`` (``self``, ``target``, another agent) and their
errors."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from test_reward_terms import build, make_events, make_frame

from uavspec.rewards._common import SELF, TARGET, body_at
from uavspec.sensors.relative import TARGET as SENSOR_TARGET
from uavspec.sim.types import BodyState, Frame, Transition


def _body(position: list[list[float]], velocity: list[list[float]] | None = None) -> BodyState:
    return make_frame(position, velocity=velocity).body


def _frame(
    position: list[list[float]],
    velocity: list[list[float]] | None = None,
    target: list[list[float]] | None = None,
    others: dict[str, BodyState] | None = None,
    step: list[int] | None = None,
    acceleration: list[list[float]] | None = None,
) -> Frame:
    frame = make_frame(position, target=target, velocity=velocity, step=step)
    if acceleration is not None:
        frame = replace(frame, body=replace(frame.body, acceleration=np.array(acceleration)))
    return replace(frame, others=others)


def _step(after: Frame, control_period: float = 0.1) -> Transition:
    """A step whose frame before is far from ``after`` (the terms read only the frame after)."""
    n = after.step.shape[0]
    before = replace(after, body=_body([[99.0, -99.0, 50.0]] * n))
    return Transition(before, after, make_events(n), control_period, 100)


def test_bodies_by_name_and_a_missing_agent() -> None:
    assert (SELF, TARGET) == ("self", SENSOR_TARGET)
    frame = _frame([[1, 2, 3]], velocity=[[4, 5, 6]], target=[[7, 8, 9]],
                   others={"b": _body([[0, 0, 1]], [[1, 0, 0]])})  # fmt: skip
    p, v = body_at(frame, "self", "t")
    assert p.tolist() == [[1, 2, 3]] and v.tolist() == [[4, 5, 6]]
    p, v = body_at(frame, "target", "t")
    assert p.tolist() == [[7, 8, 9]] and v.tolist() == [[0, 0, 0]]  # at rest
    p, v = body_at(frame, "b", "t")
    assert p.tolist() == [[0, 0, 1]] and v.tolist() == [[1, 0, 0]]
    with pytest.raises(ValueError, match=r"axis_distance reads body 'bb', .*did you mean 'b'"):
        build("axis_distance", between=("self", "bb"))(_step(frame))
    alone = _frame([[0, 0, 2]])  # the one-agent simulator: no other agents
    with pytest.raises(ValueError, match="reads body 'b', but the frame has 'self', 'target'"):
        build("axis_closing", between=("b", "self"))(_step(alone))


def test_axis_inverse_exp_with_the_floor_and_the_shift() -> None:
    # row 0: the other agent at d = (2, -1, 0): |d| floored to (2, 1, 0.5) at min_offset 0.5
    # row 1: between self and the target, d = (0, 2, 4): floored to (0.5, 2, 4)
    after = _frame([[0, 0, 2], [1, 1, 1]], target=[[50, 50, 50], [1, 3, 5]],
                   others={"b": _body([[2, -1, 2], [0, 0, 0]])})  # fmt: skip
    row0 = math.exp(0.5) + math.exp(1.0) + math.exp(2.0)  # 11.7560592...
    np.testing.assert_allclose(
        build("axis_inverse_exp", between=("self", "b"))(_step(after))[0], row0
    )
    shifted = build("axis_inverse_exp", between=("self", "b"), shift=1.0)(_step(after))
    np.testing.assert_allclose(shifted[0], row0 - 3.0)  # 8.7560592...
    np.testing.assert_allclose(shifted[0], 8.75605920, rtol=1e-8)
    to_target = build("axis_inverse_exp", between=("self", "target"), min_offset=0.25)
    # row 1: (0, 2, 4) floored at 0.25 -> exp(4) + exp(0.5) + exp(0.25)
    expected = math.exp(4.0) + math.exp(0.5) + math.exp(0.25)  # 57.5309...
    np.testing.assert_allclose(to_target(_step(after))[1], expected)
    # symmetric in a and b: |d_i| only
    swapped = build("axis_inverse_exp", between=("b", "self"))(_step(after))
    np.testing.assert_allclose(swapped[0], row0)


def test_axis_closing_counts_the_axes_of_closing_and_of_opening() -> None:
    # b at (3, -4, 5) at rest; self at the origin: d = (3, -4, 5)
    # row 0: v_a = (1, -1, 1): d * w = (3, 4, 5) > 0 on every axis -> +3 value
    # row 1: v_a = (-1, 1, -1): opening on every axis -> -3 value
    # row 2: v_a = (1, 1, 0): (3, -4, 0) -> +1 - 1 + 0 = 0
    # row 3: v_a = (2, 0, 0) and b moves (1, 0, 0): w = (1, 0, 0), d * w = (3, 0, 0) -> +1
    b = _body([[3, -4, 5]] * 4, [[0, 0, 0]] * 3 + [[1, 0, 0]])
    after = _frame([[0, 0, 0]] * 4, velocity=[[1, -1, 1], [-1, 1, -1], [1, 1, 0], [2, 0, 0]],
                   others={"b": b})  # fmt: skip
    got = build("axis_closing", between=("self", "b"), value=0.5)(_step(after))
    np.testing.assert_allclose(got, [1.5, -1.5, 0.0, 0.5])
    # b closing on self: d = -(3, -4, 5), w = v_b - v_a: the same signs
    reverse = build("axis_closing", between=("b", "self"))(_step(after))
    np.testing.assert_allclose(reverse, [3.0, -3.0, 0.0, 1.0])


def test_axis_closing_between_two_other_bodies() -> None:
    # neither body is the observer: the other agent b closing on the target (the flag)
    # b at (0, 0, 4) moving (1, -2, 0); target (10, 10, 4): d = (10, 10, 0), w = (1, -2, 0)
    after = _frame([[50, 50, 50]], target=[[10, 10, 4]],
                   others={"b": _body([[0, 0, 4]], [[1, -2, 0]])})  # fmt: skip
    np.testing.assert_allclose(build("axis_closing", between=("b", "target"))(_step(after)), [0])
    after = replace(after, others={"b": _body([[0, 0, 4]], [[1, 2, -1]])})  # d*w = (10, 20, 0)
    np.testing.assert_allclose(build("axis_closing", between=("b", "target"))(_step(after)), [2])


def test_elapsed_time_is_the_time_since_the_episode_began() -> None:
    after = _frame([[0, 0, 2]] * 3, step=[0, 1, 25])
    np.testing.assert_allclose(build("elapsed_time")(_step(after)), [0.0, 0.1, 2.5])
    np.testing.assert_allclose(build("elapsed_time")(_step(after, 0.05)), [0.0, 0.05, 1.25])
    # time_penalty is a constant -1 a step, whatever the time
    np.testing.assert_allclose(build("time_penalty")(_step(after)), [-1.0, -1.0, -1.0])


@pytest.mark.parametrize(("norm", "expected"), [("l1", [7.0, 5.0, 0.0]), ("l2", [5.0, 3.0, 0.0])])
def test_acceleration_magnitude(norm: str, expected: list[float]) -> None:
    after = _frame([[0, 0, 2]] * 3, acceleration=[[3, -4, 0], [1, -2, 2], [0, 0, 0]])
    term = build("acceleration_magnitude", norm=norm)
    assert term.reads_acceleration
    np.testing.assert_allclose(term(_step(after)), expected)


def test_acceleration_magnitude_refuses_a_frame_without_accelerations() -> None:
    after = _frame([[0, 0, 2]])  # BodyState.acceleration is None
    with pytest.raises(ValueError, match="acceleration_magnitude reads the acceleration"):
        build("acceleration_magnitude")(_step(after))


def test_only_terms_that_read_accelerations_say_so() -> None:
    from uavspec.rewards import REWARD_TERMS

    reading = [k for k in REWARD_TERMS.names() if REWARD_TERMS.get(k).reads_acceleration]
    assert reading == ["acceleration_magnitude"]


def test_axis_distance() -> None:
    # d = (3, -4, 5): |d|_1 = 12; the target at d = (0, 2, -1): 3
    after = _frame([[0, 0, 0], [1, 1, 1]], target=[[0, 0, 0], [1, 3, 0]],
                   others={"b": _body([[3, -4, 5], [1, 1, 1]])})  # fmt: skip
    np.testing.assert_allclose(build("axis_distance", between=("self", "b"), scale=2.0)(
        _step(after)), [6.0, 0.0])  # fmt: skip
    np.testing.assert_allclose(build("axis_distance", between=("target", "self"))(_step(after)),
                               [0.0, 3.0])  # fmt: skip
    # two other bodies: b and the target
    np.testing.assert_allclose(build("axis_distance", between=("b", "target"))(_step(after)),
                               [12.0, 3.0])  # fmt: skip
