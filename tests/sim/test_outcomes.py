"""Each game outcome condition against hand-computed cases, and the first-fires-wins rule."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim.outcomes import (
    OUTCOME_KINDS,
    BelowHeight,
    BelowHeightConfig,
    Bodies,
    Collision,
    CollisionConfig,
    Proximity,
    ProximityConfig,
    Separation,
    SeparationConfig,
    TimeLimit,
    TimeLimitConfig,
    build_outcomes,
    elimination,
    first_outcome,
)


def _bodies(paths: dict[str, list], alive: dict[str, list[bool]] | None = None, step=(1, 1),
            ground: float = 0.0, teams: dict | None = None) -> Bodies:  # fmt: skip
    """``paths``: name -> (R + 1, N, 3) as nested lists (the start, then each physics step)."""
    arrays = {k: np.asarray(v, dtype=float) for k, v in paths.items()}
    n = len(step)
    live = {k: np.ones(n, bool) for k in arrays}
    live.update({k: np.asarray(v) for k, v in (alive or {}).items()})
    return Bodies(arrays, live, np.asarray(step), ground, max_steps=100, teams=teams or {})


# two envs, R = 2 physics steps: a at rest at the origin
A = [[[0, 0, 0], [0, 0, 0]]] * 3


def test_euclidean_proximity_is_tested_at_every_physics_step() -> None:
    b = [[[5, 0, 0], [5, 0, 0]], [[2, 0, 0], [0.8, 0, 0]], [[1.5, 0, 0], [3, 0, 0]]]
    capture = Proximity(ProximityConfig(between=("a", "b"), within=1.0, winner="p"))
    # env 0: 2 m then 1.5 m, never within 1 m; env 1: 0.8 m after the first physics step
    np.testing.assert_array_equal(capture.fired(_bodies({"a": A, "b": b})), [False, True])


def test_the_start_of_the_decision_is_not_tested_again() -> None:
    b = [[[0.5, 0, 0], [0.5, 0, 0]], [[2, 0, 0], [2, 0, 0]], [[2, 0, 0], [2, 0, 0]]]
    capture = Proximity(ProximityConfig(between=("a", "b"), within=1.0, winner="p"))
    np.testing.assert_array_equal(capture.fired(_bodies({"a": A, "b": b})), [False, False])


def test_per_axis_proximity_needs_every_axis() -> None:
    end = [[0.9, 0.9, 0.6], [0.9, -0.9, 0.4]]
    b = [end, end, end]
    box = Proximity(ProximityConfig(between=("a", "b"), within=(1.0, 1.0, 0.5), winner="p"))
    np.testing.assert_array_equal(box.fired(_bodies({"a": A, "b": b})), [False, True])
    ball = Proximity(ProximityConfig(between=("a", "b"), within=1.0, winner="p"))
    np.testing.assert_array_equal(ball.fired(_bodies({"a": A, "b": b})), [False, False])


def test_a_dead_body_has_no_say_and_the_target_is_at_rest() -> None:
    b = [[[0.5, 0, 0], [0.5, 0, 0]]] * 3
    capture = Proximity(ProximityConfig(between=("a", "b"), within=1.0, winner="p"))
    bodies = _bodies({"a": A, "b": b}, alive={"b": [True, False]})
    np.testing.assert_array_equal(capture.fired(bodies), [True, False])
    assert capture.holds(bodies).tolist() == [True, True]
    target = [[[0, 0, 0.9], [0, 0, 2.0]]]  # (1, N, 3)
    home = Proximity(ProximityConfig(between=("a", "target"), within=1.0, winner="p"))
    np.testing.assert_array_equal(home.fired(_bodies({"a": A, "target": target})), [True, False])


def test_separation_fires_strictly_beyond_its_bound() -> None:
    b = [[[0, 0, 0], [0, 0, 0]], [[10, 0, 0], [6, 8, 0.5]], [[0, 0, 0], [0, 0, 0]]]
    apart = Separation(SeparationConfig(between=("a", "b"), beyond=10.0, winner="e"))
    # env 0: exactly 10 m (not beyond); env 1: |(6, 8, 0.5)| = 10.01 m
    np.testing.assert_array_equal(apart.fired(_bodies({"a": A, "b": b})), [False, True])


def test_below_height_is_above_the_ground() -> None:
    a = [[[0, 0, 3], [0, 0, 3]], [[0, 0, 1.6], [0, 0, 1.5]], [[0, 0, 1.6], [0, 0, 1.6]]]
    low = BelowHeight(BelowHeightConfig(body="a", height=0.5, winner="e"))
    # ground 1 m: env 0 stays 0.6 m above it, env 1 dips to 0.5 m (not below)... then
    np.testing.assert_array_equal(low.fired(_bodies({"a": a}, ground=1.0)), [False, False])
    a[2][1] = [0, 0, 1.4]  # ... and to 0.4 m at the end of the decision
    np.testing.assert_array_equal(low.fired(_bodies({"a": a}, ground=1.0)), [False, True])


def test_collision_between_two_agents_crashes_both() -> None:
    b = [[[5, 0, 0], [5, 0, 0]], [[0.6, 0, 0], [2, 0, 0]], [[2, 0, 0], [0.4, 0.4, 0.3]]]
    hit = Collision(CollisionConfig(between=("a", "b"), within=0.6, winner="tie"))
    # env 0: 0.6 m after the first physics step (at the bound); env 1: |(0.4, 0.4, 0.3)| = 0.64 m
    bodies = _bodies({"a": A, "b": b})
    np.testing.assert_array_equal(hit.fired(bodies), [True, False])
    crashed = hit.crashed(bodies)
    assert crashed.keys() == {"a", "b"}
    np.testing.assert_array_equal(crashed["a"], [True, False])
    np.testing.assert_array_equal(crashed["b"], [True, False])
    dead = _bodies({"a": A, "b": b}, alive={"a": [False, True]})
    np.testing.assert_array_equal(hit.fired(dead), [False, False])
    np.testing.assert_array_equal(hit.holds(dead), [True, False])


def test_collision_between_teams_tests_every_pair_and_names_the_colliders() -> None:
    near = [[[0.5, 0, 0], [9, 0, 0]]] * 3  # env 0: 0.5 m from the origin
    far = [[[9, 0, 0], [0, 0.2, 0]]] * 3  # env 1: 0.2 m from the origin
    teams = {"red": ("a",), "blue": ("b", "c")}
    hit = Collision(CollisionConfig(between=("red", "blue"), within=1.0, winner="red"))
    bodies = _bodies({"a": A, "b": near, "c": far}, teams=teams)
    assert hit.pairs(bodies) == [("a", "b"), ("a", "c")]
    np.testing.assert_array_equal(hit.fired(bodies), [True, True])
    crashed = hit.crashed(bodies)
    np.testing.assert_array_equal(crashed["a"], [True, True])
    np.testing.assert_array_equal(crashed["b"], [True, False])
    np.testing.assert_array_equal(crashed["c"], [False, True])
    # b and c are 9 m apart: a team with itself pairs its agents, never an agent with itself
    own = Collision(CollisionConfig(between=("blue", "blue"), within=1.0, winner="tie"))
    assert own.pairs(bodies) == [("b", "c"), ("c", "b")]
    np.testing.assert_array_equal(own.fired(bodies), [False, False])


def test_elimination_leaves_one_team_or_a_tie() -> None:
    teams = ["red", "blue", "blue", "green"]
    in_play = np.array([
        [True, True, True, True],      # everyone: goes on
        [False, True, False, True],    # red out; blue and green left: a tie
        [False, False, True, False],   # blue alone
        [True, False, False, False],   # red alone
        [False, False, False, False],  # nobody (all ended, not an elimination)
    ])  # fmt: skip
    ended, winner = elimination(in_play, teams)
    np.testing.assert_array_equal(ended, [False, True, True, True, False])
    assert winner.tolist() == ["", "tie", "blue", "red", ""]
    ended, winner = elimination(np.array([[True, False]]), ["one", "one"])  # one team: never
    assert ended.tolist() == [False] and winner.tolist() == [""]


def test_time_limit_truncates_at_its_steps_or_the_episode_limit() -> None:
    default = TimeLimit(TimeLimitConfig(winner="e"))
    assert not default.terminates
    np.testing.assert_array_equal(default.fired(_bodies({}, step=(99, 100))), [False, True])
    short = TimeLimit(TimeLimitConfig(winner="tie", max_steps=10))
    np.testing.assert_array_equal(short.fired(_bodies({}, step=(9, 10))), [False, True])


def test_the_first_outcome_that_fires_decides() -> None:
    b = [[[0.5, 0, 0], [0.5, 0, 0]]] * 3
    outcomes = build_outcomes([
        ProximityConfig(name="capture", between=("a", "b"), within=1.0, winner="p"),
        TimeLimitConfig(name="escape", winner="e"),
    ])  # fmt: skip
    bodies = _bodies({"a": A, "b": b}, alive={"b": [True, False]}, step=(100, 100))
    np.testing.assert_array_equal(first_outcome(outcomes, bodies), [1, 2])
    none = _bodies({"a": A, "b": b}, alive={"b": [False, False]}, step=(5, 5))
    np.testing.assert_array_equal(first_outcome(outcomes, none), [0, 0])


def test_outcome_names_are_unique() -> None:
    with pytest.raises(ValueError, match="duplicates"):
        build_outcomes([TimeLimitConfig(winner="a"), TimeLimitConfig(winner="b")])


@pytest.mark.parametrize("kind", OUTCOME_KINDS.names())
def test_every_kind_documents_its_condition_and_fields(kind: str) -> None:
    cls = OUTCOME_KINDS.get(kind)
    assert cls.__doc__ and "``" in cls.__doc__
    for name, field in cls.Config.model_fields.items():
        assert name == "kind" or field.description, f"{kind}.{name} has no description"
