"""The airstrike terms of Källström & Heintz 2020 against hand-computed steps: formation
(Eqs. 10-11), jammer_alignment (12-14) and distance_progress (9)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from test_reward_terms import build, make_events, make_frame

from uavspec.sim.types import BodyState, Frame, Transition


def _frame(position, yaw=None, target=None, others=None) -> Frame:
    frame = make_frame(position, target=target, yaw=yaw)
    return replace(frame, others=others)


def _body(position) -> BodyState:
    return make_frame(position).body


def _step(before: Frame, after: Frame) -> Transition:
    return Transition(before, after, make_events(after.step.shape[0]), 1.0, 300)


def test_formation_penalises_the_distance_to_the_point_behind_the_leader() -> None:
    # leader at (10 km, 0), target at (40 km, 0): the reference point is 5 km behind, (5 km, 0)
    strike = _body([[10_000.0, 0.0, 0.0], [10_000.0, 0.0, 0.0]])
    after = _frame([[5_000.0, 0.0, 0.0], [5_000.0, 3_000.0, 0.0]],
                   target=[[40_000.0, 0.0, 0.0]] * 2, others={"strike": strike})  # fmt: skip
    term = build("formation", between=("strike", "target"))
    np.testing.assert_allclose(term(_step(after, after)), [0.0, 3.0])  # km
    # a diagonal line: target at (10 km + 3, 4) km -> u = (0.6, 0.8), p_ref = leader - 5 u
    diagonal = _frame([[0.0, 0.0, 0.0]], target=[[13_000.0, 4_000.0, 0.0]],
                      others={"strike": _body([[10_000.0, 0.0, 0.0]])})  # fmt: skip
    ref = np.array([10_000.0 - 3_000.0, -4_000.0, 0.0])
    expected = np.linalg.norm(ref) / 1000.0
    np.testing.assert_allclose(term(_step(diagonal, diagonal)), [expected])


def test_formation_with_the_leader_at_the_goal_is_the_distance_to_the_leader() -> None:
    after = _frame([[3_000.0, 4_000.0, 0.0]], target=[[0.0, 0.0, 0.0]],
                   others={"strike": _body([[0.0, 0.0, 0.0]])})  # fmt: skip
    assert build("formation", between=("strike", "target"))(_step(after, after)) == [5.0]


def test_jammer_alignment_pays_only_with_both_bodies_in_the_cone() -> None:
    fov = math.radians(60.0)
    # escort at the origin heading +x; strike 10 deg left, target 20 deg right: both inside
    strike = [math.cos(math.radians(10)), math.sin(math.radians(10)), 0.0]
    target = [math.cos(math.radians(-20)), math.sin(math.radians(-20)), 0.0]
    after = _frame([[0.0, 0.0, 0.0]], yaw=[0.0], target=[[10_000 * t for t in target]],
                   others={"strike": _body([[5_000 * s for s in strike]])})  # fmt: skip
    term = build("jammer_alignment", between=("strike", "target"))
    expected = (fov - math.radians(10) - math.radians(20)) / fov
    np.testing.assert_allclose(term(_step(after, after)), [expected])
    # the escort turns 15 deg left: the target is 35 deg off, outside the 30 deg half-angle
    turned = _frame([[0.0, 0.0, 0.0]], yaw=[math.radians(15)], target=after.target,
                    others=after.others)  # fmt: skip
    assert term(_step(turned, turned)).tolist() == [0.0]
    # on the axis: full reward
    ahead = _frame([[0.0, 0.0, 0.0]], yaw=[0.0], target=[[9_000.0, 0.0, 0.0]],
                   others={"strike": _body([[4_000.0, 0.0, 0.0]])})  # fmt: skip
    assert term(_step(ahead, ahead)).tolist() == pytest.approx([1.0])


def test_distance_progress_is_the_approach_in_km() -> None:
    before = _frame([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], target=[[30_000.0, 0.0, 0.0]] * 2)
    after = _frame([[250.0, 0.0, 0.0], [-100.0, 0.0, 0.0]], target=[[30_000.0, 0.0, 0.0]] * 2)
    np.testing.assert_allclose(build("distance_progress")(_step(before, after)), [0.25, -0.1])
    # between two agents
    b0 = _frame([[0.0, 0.0, 0.0]], others={"escort": _body([[2_000.0, 0.0, 0.0]])})
    b1 = _frame([[500.0, 0.0, 0.0]], others={"escort": _body([[2_000.0, 0.0, 0.0]])})
    term = build("distance_progress", between=("self", "escort"), scale=1.0)
    assert term(_step(b0, b1)).tolist() == [500.0]
