"""Per-episode parameter schedules and named scenario parameters that spawns read."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from uavspec.envs.core import BatchedSim
from uavspec.envs.game import BatchedGame
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.envs.randomise import DomainRandomiser, describe_randomised
from uavspec.envs.schedule import ParameterSchedule
from uavspec.envs.vector import UavVectorEnv
from uavspec.errors import SpecError
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment

QUICKSTART = "specs/quickstart.yaml"
PURSUIT = "specs/pursuit_1v1.yaml"
R = "scenario.parameters.R"
N = 3
SEGMENTS = [
    ScheduleSegment(path=R, low=5.0, high=5.0, until_episode=4),
    ScheduleSegment(path=R, low=5.0, high=10.0, until_episode=10),
    ScheduleSegment(path=R, low=10.0, high=18.0),
]
BOUNDS = [(5.0, 5.0), (5.0, 10.0), (10.0, 18.0)]
CIRCLE = {
    "scenario.parameters": {"R": 8.0},
    "scenario.target.spawn": {"kind": "annulus", "radius": [0, "R"], "height": [2, 6]},
    "scenario.agents.0.spawn": {"kind": "annulus", "radius": ["R", "R"], "height": [3, 4]},
}


def _expected_segment(episodes: int) -> int:
    return 0 if episodes < 4 else 1 if episodes < 10 else 2


def _circle_spec(**extra: Any) -> Spec:
    return load_spec(QUICKSTART, {**CIRCLE, **extra})


def _horizontal(points: np.ndarray) -> np.ndarray:
    return np.hypot(points[:, 0], points[:, 1])


def test_the_schedule_switches_at_the_episode_counts_one_at_a_time() -> None:
    schedule = ParameterSchedule(SEGMENTS, N)
    randomiser = DomainRandomiser({R: 8.0, "other": 1.0}, N, seed=5, schedule=schedule)
    assert randomiser.random == [R]
    for count in range(16):
        env = count % N  # one episode ends, its env starts the next
        mask = np.arange(N) == env
        randomiser.reset(mask)
        segment = _expected_segment(count)
        assert schedule.segment(R) == segment and schedule.current()[R][env] == segment
        low, high = BOUNDS[segment]
        assert low <= randomiser.values[R][env] <= high
        assert randomiser.values["other"][env] == 1.0
        schedule.record(episodes=1, steps=7)
    assert (schedule.episodes, schedule.steps) == (16, 112)
    info = schedule.info()
    assert info[R] == {"segment": 2, "low": 10.0, "high": 18.0}


def test_until_step_counts_env_steps() -> None:
    segments = [
        ScheduleSegment(path=R, low=1.0, high=2.0, until_step=10),
        ScheduleSegment(path=R, low=3.0, high=4.0),
    ]
    schedule = ParameterSchedule(segments, N)
    schedule.record(episodes=0, steps=9)
    assert schedule.segment(R) == 0
    schedule.record(episodes=0, steps=1)
    assert schedule.segment(R) == 1
    assert schedule.distribution(R).support == (3.0, 4.0)


def test_a_path_the_randomiser_does_not_hold_cannot_be_scheduled() -> None:
    segments = [ScheduleSegment(path="scenario.world.ceiling", low=1.0, high=2.0)]
    with pytest.raises(ValueError, match=r"cannot schedule scenario\.world\.ceiling"):
        DomainRandomiser({R: 1.0}, N, 0, ParameterSchedule(segments, N))


def _staggered_run(sim: BatchedSim, steps: int) -> list[tuple[int, int, float]]:
    """Step with staggered episode ends; every (env, count at its start, drawn R), checked
    against the sim's own count and segments as it goes."""
    action = np.zeros((N, sim.action_size))
    sim.reset()
    drawn = [(i, 0, float(sim.randomised()[R][i])) for i in range(N)]
    finished = 0
    for t in range(steps):
        if t in (1, 2):  # restart env t mid-episode: no finished episode, ends are staggered
            mask = np.arange(N) == t
            sim.reset(mask)
            drawn[t] = (t, finished, float(sim.randomised()[R][t]))
        result = sim.step(action)
        done = result.terminated | result.truncated
        finished += int(done.sum())
        assert sim.schedule is not None and sim.schedule.episodes == finished
        if done.any():
            sim.reset(done)
            values, segments = sim.randomised()[R], sim.scheduled()[R]
            for i in np.flatnonzero(done):
                assert segments[i] == _expected_segment(finished)
                drawn.append((int(i), finished, float(values[i])))
    return drawn


def test_every_episode_draws_from_the_segment_current_at_its_start() -> None:
    spec = _circle_spec(**{"termination.max_steps": 4})
    sim = BatchedSim(spec, N, 7, schedule=SEGMENTS)
    drawn = _staggered_run(sim, 40)
    counts = sorted({count for _, count, _ in drawn})
    assert counts[:15] == list(range(15))  # staggered: the count goes up one at a time
    for _, count, value in drawn:
        low, high = BOUNDS[_expected_segment(count)]
        assert low <= value <= high, (count, value)
    assert {_expected_segment(c) for _, c, _ in drawn} == {0, 1, 2}
    assert sim.schedule is not None and sim.schedule.steps > 0
    again = BatchedSim(spec, N, 7, schedule=SEGMENTS)
    assert _staggered_run(again, 40) == drawn  # same seed: the same draws
    other = BatchedSim(spec, N, 8, schedule=SEGMENTS)
    assert _staggered_run(other, 40) != drawn


def test_agents_spawn_on_the_circle_and_the_target_inside_the_same_radius() -> None:
    spec = _circle_spec(**{"scenario.parameters.R": {"dist": "uniform", "low": 4, "high": 15}})
    assert f"{R} ~ uniform[4, 15]" in describe_randomised(spec)
    n = 32
    sim = BatchedSim(spec, n, 3)
    for k in range(3):
        sim.reset() if k == 0 else sim.reset(np.arange(n) % 2 == k % 2)
        radius = sim.randomised()[R]
        start = sim.dynamics.body(sim.state).position
        np.testing.assert_allclose(_horizontal(start), radius, rtol=1e-9)
        assert np.all(_horizontal(sim.target) <= radius + 1e-9)
    assert len(set(radius.tolist())) == n


def test_a_fixed_named_radius_gives_the_numbers_of_the_plain_range() -> None:
    plain = load_spec(QUICKSTART)
    named = load_spec(
        QUICKSTART,
        {
            "scenario.parameters": {"R": 14.0},
            "scenario.target.spawn.radius": [8, "R"],
        },
    )
    a, b = BatchedSim(plain, 8, 2), BatchedSim(named, 8, 2)
    np.testing.assert_array_equal(a.reset(), b.reset())
    np.testing.assert_array_equal(a.target, b.target)
    action = np.full((8, a.action_size), 0.3)
    for _ in range(5):
        np.testing.assert_array_equal(a.step(action).observation, b.step(action).observation)


def test_unknown_or_negative_parameters_are_spec_errors() -> None:
    with pytest.raises(SpecError, match="does not define"):
        load_spec(QUICKSTART, {"scenario.target.spawn.radius": [0, "Q"]})
    with pytest.raises(SpecError, match="can be negative"):
        load_spec(QUICKSTART, {**CIRCLE, "scenario.parameters.R": -1.0})
    with pytest.raises(SpecError, match="not inside the world"):
        load_spec(QUICKSTART, {**CIRCLE, "scenario.parameters.R": 30.0})


def test_the_vector_env_reports_the_segment_of_each_ending_episode() -> None:
    spec = _circle_spec(**{"termination.max_steps": 3})
    env = UavVectorEnv(spec, N, seed=1, autoreset_mode=AutoresetMode.SAME_STEP, schedule=SEGMENTS)
    _, infos = env.reset()
    assert infos["schedule"][R].tolist() == [0, 0, 0]
    seen = []
    for _ in range(12):
        _, _, _, _, infos = env.step(np.zeros((N, env.sim.action_size)))
        if "episode" in infos:
            seen.append(infos["episode"]["schedule"][R].tolist())
    # episodes start at counts 0, 3, 6, 9 (segments 0, 0, 1, 1); the next ones at 12 (2)
    assert seen == [[0, 0, 0], [0, 0, 0], [1, 1, 1], [1, 1, 1]]
    assert env.sim.schedule is not None and env.sim.schedule.episodes == 12
    assert env.sim.scheduled()[R].tolist() == [2, 2, 2]
    unscheduled = UavVectorEnv(spec, N, seed=1)
    assert unscheduled.sim.schedule is None and "schedule" not in unscheduled.reset()[1]
    assert unscheduled.sim.randomised() == {}  # the base value R = 8 everywhere


def _pursuit_circle() -> Spec:
    return load_spec(
        PURSUIT,
        {
            "scenario.parameters": {"R": 8.0},
            "scenario.agents.0.spawn": {"kind": "annulus", "radius": ["R", "R"], "height": [3, 6]},
            "scenario.agents.1.spawn": {"kind": "annulus", "radius": [0, "R"], "height": [3, 6]},
            "termination.max_steps": 5,
        },
        several_agents=True,
    )


def test_games_draw_the_schedule_and_share_one_radius_per_game() -> None:
    spec = _pursuit_circle()
    game = BatchedGame(spec, N, 4, schedule=SEGMENTS)
    game.reset()
    assert game.schedule is not None
    finished = 0
    actions = {a: np.zeros((N, game.spaces[a].action_size)) for a in game.agents}
    for _ in range(40):
        game.step(actions)
        done = game.done.copy()
        finished += int(done.sum())
        assert game.schedule.episodes == finished
        if done.any():
            game.reset(done)
            radius = game.randomised()[R]
            positions = game.positions()
            segments = game.scheduled()[R]
            for i in np.flatnonzero(done):
                low, high = BOUNDS[_expected_segment(finished)]
                assert segments[i] == _expected_segment(finished)
                assert low <= radius[i] <= high
            first, second = (positions[a] for a in game.agents)
            np.testing.assert_allclose(_horizontal(first), radius, rtol=1e-9)
            assert np.all(_horizontal(second) <= radius + 1e-9)
    assert finished >= 10


def test_the_game_vector_env_reports_the_schedule() -> None:
    env = GameVectorEnv(_pursuit_circle(), N, seed=0, schedule=SEGMENTS)
    env.reset()
    reported = []
    for _ in range(30):
        actions = {a: np.zeros((N, s.shape[0])) for a, s in env.action_spaces.items()}
        _, _, _, _, infos = env.step(actions)
        if infos["game"]["done"].any():
            reported.append(infos["game"]["schedule"][R][infos["game"]["done"]].tolist())
    assert reported and reported[0][0] == 0
    assert env.game.schedule is not None and env.game.schedule.episodes >= 3
