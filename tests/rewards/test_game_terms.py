"""The terms between agents of a game against hand-computed steps: capture, team_outcome and
agent_distance; a one-agent transition (no game) is a clear error."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_reward_terms import build, make_events, make_frame, make_scene

from uavspec.sim.types import Frame, GameResult, Transition


def _game(team: str, outcome: list[str], winner: list[str]) -> Transition:
    n = len(outcome)
    frame = make_frame([[0, 0, 2]] * n)
    game = GameResult(
        team, np.array(outcome, dtype=object), np.array(winner, dtype=object), np.zeros(n, bool)
    )
    return Transition(frame, frame, make_events(n), 0.1, 100, game)


def test_capture_pays_once_on_the_named_outcome() -> None:
    step = _game("evaders", ["running", "capture", "escape", "eliminated"],
                 ["", "pursuers", "evaders", "pursuers"])  # fmt: skip
    np.testing.assert_array_equal(build("capture", outcome="capture")(step), [0, 1, 0, 0])
    np.testing.assert_array_equal(build("capture", outcome="eliminated")(step), [0, 0, 0, 1])


@pytest.mark.parametrize(
    ("team", "expected"),
    [("pursuers", [0.0, 2.0, -3.0, 0.5, 0.5]), ("evaders", [0.0, -3.0, 2.0, 0.5, 0.5])],
)
def test_team_outcome_by_the_agents_team(team: str, expected: list[float]) -> None:
    # running; the pursuers win; the evaders win; a tie; all_ended (no winner): a tie
    step = _game(team, ["running", "capture", "escape", "collision", "all_ended"],
                 ["", "pursuers", "evaders", "tie", ""])  # fmt: skip
    term = build("team_outcome", win=2.0, loss=-3.0, tie=0.5)
    np.testing.assert_array_equal(term(step), expected)


def _with_other(position: list[list[float]], other: list[list[float]]) -> Frame:
    return replace(make_frame(position), others={"b": make_frame(other).body})


@pytest.mark.parametrize(("shape", "expected"), [("linear", [-0.5, -0.1]),
                                                 ("exponential", np.exp([-0.5, -0.1]))])  # fmt: skip
def test_agent_distance_after_the_step(shape: str, expected: list[float]) -> None:
    before = _with_other([[0, 0, 2]] * 2, [[50, 0, 2]] * 2)  # not read
    after = _with_other([[0, 0, 2], [1, 1, 1]], [[3, 4, 2], [1, 1, 2]])  # 5 m and 1 m
    term = build("agent_distance", other="b", shape=shape, scale=10.0)
    np.testing.assert_allclose(term(Transition(before, after, make_events(2), 0.1, 100)),
                               expected)  # fmt: skip


def test_agent_distance_scales_by_the_horizontal_extent_by_default() -> None:
    after = _with_other([[0, 0, 2]], [[0, 10, 2]])
    term = build("agent_distance", scene=make_scene(world_x=(-30.0, 30.0), world_y=(-40.0, 40.0)),
                 other="b")  # fmt: skip
    np.testing.assert_allclose(term(Transition(after, after, make_events(1), 0.1, 100)), [-0.1])


@pytest.mark.parametrize("kind", ["capture", "team_outcome"])
def test_game_terms_refuse_a_one_agent_transition(kind: str) -> None:
    frame = make_frame([[0, 0, 2]])
    term = build(kind, **({"outcome": "capture"} if kind == "capture" else {}))
    assert term.needs_game
    with pytest.raises(ValueError, match=f"{kind!r} reads the game's outcome"):
        term(Transition(frame, frame, make_events(1), 0.1, 100))


def test_agent_distance_names_a_missing_agent() -> None:
    frame = make_frame([[0, 0, 2]])
    with pytest.raises(ValueError, match="agent_distance reads agent 'b'"):
        build("agent_distance", other="b")(Transition(frame, frame, make_events(1), 0.1, 100))
