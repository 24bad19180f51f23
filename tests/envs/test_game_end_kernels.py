"""The end of a game step: the compiled algebra (``_terminal_kernel``) against the numpy
reference, on hand-made cases (several agents per team, elimination, ties, the time limits) and
on random ones; and a game's numbers under both backends, with resets."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from game_specs import pursuit, three_agents

from uavspec.envs.compiler import compile_world
from uavspec.envs.game import BatchedGame, _event_codes
from uavspec.sim import _jit
from uavspec.sim import world as world_module
from uavspec.sim._jit import Backend
from uavspec.sim.types import Events, Frame
from uavspec.sim.world import World

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")

# THREE: hunter (red), blue_1 and blue_2 (blue); outcomes caught_1, caught_2, time_limit (blue)
RUNNING, CAUGHT_1, TIME_LIMIT, ELIMINATED, ALL_ENDED, TIMEOUT = 0, 1, 3, 4, 5, 6


def _world(tmp_path: Path, overrides: dict | None = None) -> World:
    return compile_world(three_agents(tmp_path, overrides))


def _decided(world: World, backend: str, *arrays: np.ndarray) -> world_module.Decided:
    with _jit.use_backend(backend):
        return world_module._decided(world, *arrays)


def _cases(rows: list[tuple[list[bool], list[bool], int, bool]]) -> tuple[np.ndarray, ...]:
    """(own_end, alive, code, timeout) arrays from rows of (own_end, alive, code, timeout)."""
    own_end = np.array([r[0] for r in rows])
    alive = np.array([r[1] for r in rows])
    code = np.array([r[2] for r in rows], dtype=np.int64)
    timeout = np.array([r[3] for r in rows])
    return own_end, alive, code, timeout


F, T = False, True
ALL = [T, T, T]
NONE = [F, F, F]
HAND = [  # own_end, alive (hunter, blue_1, blue_2), first outcome fired, episode limit
    (NONE, ALL, RUNNING, F),  # 0 nothing happens
    ([F, T, F], ALL, RUNNING, F),  # 1 blue_1 crashes, blue_2 plays on
    ([F, T, T], ALL, RUNNING, F),  # 2 both blues crash: blue eliminated, red wins
    ([T, T, T], ALL, RUNNING, F),  # 3 everyone crashes: all ended, no winner
    (NONE, ALL, TIME_LIMIT, F),  # 4 the time-limit outcome: truncated, blue wins
    (NONE, ALL, RUNNING, T),  # 5 the episode limit: truncated, no winner
    ([F, T, F], ALL, CAUGHT_1, F),  # 6 a capture on the step blue_1 crashes: red wins
    (NONE, NONE, RUNNING, T),  # 7 a game already over stays as it was
    ([F, F, T], [T, F, T], RUNNING, F),  # 8 blue_1 dead before, blue_2 crashes: red wins
    ([T, F, F], [T, T, T], RUNNING, T),  # 9 the hunter crashes at the limit: blue wins
]


@pytest.mark.parametrize("backend", _jit.BACKENDS)
def test_hand_made_ends_of_a_one_against_two_game(tmp_path: Path, backend: str) -> None:
    world = _world(tmp_path)
    terminated, truncated, left, outcome, winner = _decided(world, backend, *_cases(HAND))
    np.testing.assert_array_equal(
        outcome, [0, 0, ELIMINATED, ALL_ENDED, TIME_LIMIT, TIMEOUT, CAUGHT_1, 0, ELIMINATED,
                  ELIMINATED],
    )  # fmt: skip
    assert winner.tolist() == ["", "", "red", "", "blue", "", "red", "", "red", "blue"]
    np.testing.assert_array_equal(
        terminated,
        [NONE, [F, T, F], ALL, ALL, NONE, NONE, ALL, NONE, [T, F, T], [T, T, T]],
    )
    np.testing.assert_array_equal(
        truncated, [NONE, NONE, NONE, NONE, ALL, ALL, NONE, NONE, NONE, NONE]
    )
    np.testing.assert_array_equal(
        left, [ALL, [T, F, T], NONE, NONE, NONE, NONE, NONE, NONE, NONE, NONE]
    )


@pytest.mark.parametrize("backend", _jit.BACKENDS)
def test_three_teams_tie_when_two_are_left_and_elimination_can_be_off(
    tmp_path: Path, backend: str
) -> None:
    rows = [
        ([T, F, F], ALL, RUNNING, F),  # the hunter (red) out: blue and green left, a tie
        ([T, T, F], ALL, RUNNING, F),  # only green left: green wins
        ([F, T, F], ALL, RUNNING, F),  # blue out: red and green left, a tie
    ]
    green = _world(tmp_path, {"scenario.agents.2.team": "green"})
    _, _, _, outcome, winner = _decided(green, backend, *_cases(rows))
    np.testing.assert_array_equal(outcome, [ELIMINATED] * 3)
    assert winner.tolist() == ["tie", "green", "tie"]
    off = _world(tmp_path, {"termination.elimination": False})
    rows = [([F, T, T], ALL, RUNNING, F), ([T, T, T], ALL, RUNNING, F)]
    terminated, _, left, outcome, winner = _decided(off, backend, *_cases(rows))
    np.testing.assert_array_equal(outcome, [RUNNING, ALL_ENDED])
    assert winner.tolist() == ["", ""]
    np.testing.assert_array_equal(terminated, [[F, T, T], ALL])
    np.testing.assert_array_equal(left, [[T, F, F], NONE])


VARIANTS: list[dict[str, Any] | None] = [
    None,
    {"scenario.agents.2.team": "green"},
    {"termination.elimination": False},
    {"outcomes": []},
    {"outcomes": [{"kind": "time_limit", "name": "late", "max_steps": 5, "winner": "tie"}]},
    {"scenario.agents.1.team": "red", "scenario.agents.2.team": "red", "outcomes": []},  # one team
]


@pytest.mark.parametrize("overrides", VARIANTS)
def test_the_kernel_gives_the_numpy_reference_numbers(tmp_path: Path, overrides: dict) -> None:
    world = _world(tmp_path, overrides)
    rng = np.random.default_rng(3)
    n, m, k = 500, len(world.agents), len(world.outcomes)
    own_end = rng.random((n, m)) < 0.3
    alive = rng.random((n, m)) < 0.8
    code = rng.integers(0, k + 1, n) * (rng.random(n) < 0.5)
    timeout = rng.random(n) < 0.2
    fast = _decided(world, "numba", own_end, alive, code, timeout)
    ref = _decided(world, "numpy", own_end, alive, code, timeout)
    for a, b in zip(fast[:4], ref[:4], strict=True):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)
    assert fast[4].dtype == ref[4].dtype == object
    assert fast[4].tolist() == ref[4].tolist()


def test_event_codes_kernel_gives_the_numpy_reference_numbers() -> None:
    rng = np.random.default_rng(5)
    n = 400
    flags = [rng.random(n) < p for p in (0.1, 0.1, 0.1, 0.1, 0.2, 0.05)]
    events = Events(*flags)
    ended = rng.random(n) < 0.5
    collided = rng.random(n) < 0.2
    zeros = np.zeros(n, dtype=np.int64)
    with _jit.use_backend("numba"):
        fast = _event_codes(events, ended, collided, zeros)
    with _jit.use_backend("numpy"):
        ref = _event_codes(events, ended, collided, zeros)
    assert fast.dtype == ref.dtype == np.int64
    np.testing.assert_array_equal(fast, ref)
    assert set(np.unique(fast)) == {0, 1, 2, 3, 4, 5, 6}  # every event, crash_agent (6) too


def _play(game: BatchedGame, steps: int, seed: int) -> list[np.ndarray]:
    """Every array a game returns over ``steps`` steps with random actions, resetting the
    finished games (and a few running ones, so that resets of some rows are exercised)."""
    rng = np.random.default_rng(seed)
    out = list(game.reset().values())
    n = game.num_envs
    for _ in range(steps):
        actions = {a: rng.uniform(-1, 1, (n, game.spaces[a].action_size)) for a in game.agents}
        obs, reward, terminated, truncated, infos = game.step(actions)
        for name in game.agents:
            out += [obs[name], reward[name], terminated[name], truncated[name]]
            info = infos[name]
            out += [*info["reward_terms"].values(), info["reward_vector"], info["alive"]]
            out += [np.asarray(info[k], dtype=str) for k in ("event", "outcome", "winner")]
        mask = game.done | (rng.random(n) < 0.05)
        out += list(game.reset(mask).values())
    return out


CLOSE = {"kind": "uniform_box", "low": [-3, -3, 0.6], "high": [3, 3, 3]}


@pytest.mark.parametrize("which", ["pursuit", "three"])
def test_a_game_gives_the_same_numbers_under_both_backends(tmp_path: Path, which: str) -> None:
    if which == "pursuit":
        crash = {"kind": "collision", "name": "crash", "between": ["pursuers", "evaders"],
                 "within": 1.0, "winner": "tie"}  # fmt: skip
        capture = {"kind": "proximity", "name": "capture", "between": ["pursuer", "evader"],
                   "within": 2.0, "winner": "pursuers"}  # fmt: skip
        over = {"scenario.agents.0.spawn": CLOSE, "scenario.agents.1.spawn": CLOSE,
                "outcomes": [crash, capture], "termination.max_steps": 30}  # fmt: skip
        spec = pursuit(over)
    else:
        over = {f"scenario.agents.{i}.spawn": CLOSE for i in range(3)}
        spec = three_agents(tmp_path, {**over, "scenario.agents.2.team": "green"})
    runs = [_play(BatchedGame(spec, 64, seed=1, backend=b), 60, 2) for b in _jit.BACKENDS]
    assert len(runs[0]) == len(runs[1])
    for a, b in zip(*runs, strict=True):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)  # point masses: the kernels' numbers, bit for bit


def _frame_arrays(frame: Frame) -> list[np.ndarray]:
    body = frame.body
    out = [body.position, body.velocity, body.attitude, body.angular_velocity,
           np.asarray(body.acceleration), frame.target, frame.action, frame.step]  # fmt: skip
    for other in (frame.others or {}).values():
        out += [other.position, other.velocity, other.attitude, other.angular_velocity]
    return out


@pytest.mark.parametrize("backend", _jit.BACKENDS)
def test_a_reset_derives_the_frames_of_every_row_again(tmp_path: Path, backend: Backend) -> None:
    """The frames after a reset of some games (their rows' bodies derived alone) are those
    derived from the new state as a whole; a group of two agents too."""
    game = BatchedGame(three_agents(tmp_path), 50, seed=0, backend=backend)
    game.reset()
    rng = np.random.default_rng(0)
    with _jit.use_backend(backend):
        for _ in range(5):
            game.step({a: rng.uniform(-1, 1, (50, game.spaces[a].action_size))
                       for a in game.agents})  # fmt: skip
        mask = rng.random(50) < 0.3
        game.reset(mask)
        assert game.state is not None
        whole = world_module.frames_of(game.world, game.state)
    for got, want in zip(game.frames, whole, strict=True):
        for a, b in zip(_frame_arrays(got), _frame_arrays(want), strict=True):
            np.testing.assert_array_equal(a, b)
