"""The paper-faithful reward forms (Sujecki & Frąszczak 2026, Table 1): the obstacle trigger
as an event on entering the zone, and the Stable Flight Behavior term."""

from __future__ import annotations

import math

import numpy as np
from test_reward_terms import build, make_events, make_frame, make_transition


def test_obstacle_trigger_on_entry_fires_once_per_entry_and_resets() -> None:
    frame = make_frame([[0, 0, 5]] * 2)
    term = build("obstacle_trigger", mode="on_entry")
    term.reset(2, np.ones(2, dtype=bool))
    inside = [[True, False], [True, True], [False, True], [True, True]]
    got = [term(make_transition(frame, frame, make_events(2, obstacle_trigger=z))) for z in inside]
    np.testing.assert_allclose(got, [[-1, 0], [0, -1], [0, 0], [-1, 0]])
    term.reset(2, np.array([False, True]))  # env 1's episode ended inside: it enters again
    got = term(make_transition(frame, frame, make_events(2, obstacle_trigger=[True, True])))
    np.testing.assert_allclose(got, [0, -1])
    dense = build("obstacle_trigger")
    np.testing.assert_allclose(
        dense(make_transition(frame, frame, make_events(2, obstacle_trigger=[True, True]))),
        [-1, -1],
    )


def test_stable_flight_pays_only_when_every_criterion_holds() -> None:
    # env 0 stable; 1 spins at 90 deg/s; 2 changes speed by 0.5 m/s in 0.1 s (5 m/s^2);
    # 3 jumps the pitch command by 0.5; 4 just inside every threshold
    rate = math.radians(59.0)
    before = make_frame(
        [[0, 0, 5]] * 5,
        velocity=[[1, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0]],
        action=[[0.0, 0, 0.1, 0]] * 5,
    )
    after = make_frame(
        [[0, 0, 5]] * 5,
        velocity=[[1.1, 0, 0], [1, 0, 0], [1.5, 0, 0], [1, 0, 0], [1.29, 0, 0]],
        omega=[[0, 0, 0], [0, 0, math.radians(90.0)], [0, 0, 0], [0, 0, 0], [rate, 0, 0]],
        action=[
            [0.0, 0, 0.2, 0],
            [0.0, 0, 0.1, 0],
            [0.0, 0, 0.1, 0],
            [0.0, 0, 0.6, 0],
            [0.29, 0, 0.1, 0],
        ],
    )
    term = build("stable_flight")
    np.testing.assert_allclose(term(make_transition(before, after)), [1, 0, 0, 0, 1])
    strict = build("stable_flight", max_acceleration=2.0)
    np.testing.assert_allclose(strict(make_transition(before, after)), [1, 0, 0, 0, 0])
