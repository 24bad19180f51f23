"""BatchedSim as the one-agent view of sim/world.py: its state is a WorldState, resets in place
give the numbers of pure resets, and the hot path's shortcuts build what the constructors do."""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest

from uavspec.envs.core import BatchedSim
from uavspec.envs.game import BatchedGame
from uavspec.sim.types import Frame
from uavspec.sim.world import (
    Draws,
    Streams,
    WorldState,
    events_of,
    frames_of,
    initial,
    terminal,
    transition,
)
from uavspec.spec.loader import load_spec

SPECS = Path(__file__).resolve().parents[2] / "specs"
TREES = SPECS / "point_mass.yaml"  # random trees and rays: obstacle rows to reset


def _same(a: object, b: object) -> None:
    """Field by field (arrays, tuples and dicts of arrays) equal."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys()
        for k in a:
            _same(a[k], b[k])
    elif isinstance(a, tuple | list):
        assert isinstance(b, tuple | list) and len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            _same(x, y)
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b)
    elif hasattr(a, "__dataclass_fields__"):
        assert type(a) is type(b)
        for f in fields(a):  # type: ignore[arg-type]
            _same(getattr(a, f.name), getattr(b, f.name))
    else:
        assert a == b


def test_the_sims_arrays_are_its_world_states() -> None:
    sim = BatchedSim(load_spec(TREES), 3, 0)
    assert sim.world_state is None and sim.state == {}
    sim.reset()
    state = sim.world_state
    assert isinstance(state, WorldState) and len(sim.world.groups) == 1
    assert sim.state is state.dynamics[0] and sim.target is state.target
    assert sim.obstacles is state.obstacles[0] is state.world_obstacles
    assert sim.gust is state.gust and sim.wind is state.wind and sim.steps is state.steps
    sim.step(np.zeros((3, sim.action_size)))
    assert sim.steps.tolist() == [1, 1, 1] and sim.action is sim.world_state.action[0]


def test_the_first_reset_must_start_every_env() -> None:
    sim = BatchedSim(load_spec(TREES), 3, 0)
    with pytest.raises(ValueError, match="must reset every env"):
        sim.reset(np.array([True, False, True]))


@pytest.mark.parametrize("in_place", [False, True])
def test_resets_in_place_give_the_numbers_of_pure_resets(in_place: bool) -> None:
    """The same draws either way; a pure reset leaves the old state's arrays as they were."""
    sim = BatchedSim(load_spec(TREES), 4, 2)
    sim.reset()
    w, draws = sim.world, Draws(sim.randomiser.values, sim.randomiser.random)
    for _ in range(3):
        sim.step(np.random.default_rng(0).uniform(-1, 1, (4, sim.action_size)))
    before = sim.world_state
    assert before is not None
    kept = {"target": before.target.copy(), "trees": before.world_obstacles.cylinders.copy()}
    mask = np.array([False, True, False, True])
    rngs = [np.random.default_rng(7), np.random.default_rng(8)]
    pure = initial(w, draws, mask, Streams(*rngs), before)
    rngs = [np.random.default_rng(7), np.random.default_rng(8)]
    again = initial(w, draws, mask, Streams(*rngs), before, in_place=in_place)
    _same(pure, again)
    if in_place:
        assert again.target is before.target  # written into the old state's arrays
    else:
        np.testing.assert_array_equal(before.target, kept["target"])
        np.testing.assert_array_equal(before.world_obstacles.cylinders, kept["trees"])
    assert not np.array_equal(pure.target[mask], kept["target"][mask])
    np.testing.assert_array_equal(pure.target[~mask], kept["target"][~mask])


def test_the_hot_paths_build_what_the_constructors_build() -> None:
    """transition's state and the one-agent frame skip the frozen dataclasses' __init__."""
    assert not hasattr(WorldState, "__post_init__") and not hasattr(Frame, "__post_init__")
    sim = BatchedSim(load_spec(TREES), 3, 1)
    sim.reset()
    state = sim.world_state
    assert state is not None
    rng = np.random.default_rng(3)
    action = {sim.world.agents[0]: rng.uniform(-1, 1, (3, sim.action_size))}
    after, paths = transition(sim.world, state, action, sim.streams)
    assert type(after) is WorldState
    _same(after, replace(state, dynamics=after.dynamics, action=after.action,
                         steps=after.steps, gust=after.gust, acceleration=after.acceleration))  # fmt: skip
    assert after.everyone_alive and set(vars(after)) == {f.name for f in fields(WorldState)} | {
        "everyone_alive"
    }
    (frame,) = frames_of(sim.world, after)
    body = sim.dynamics.body(after.dynamics[0])
    _same(frame, Frame(body, after.target, after.obstacles[0], after.action[0], after.steps))
    assert set(vars(frame)) == {f.name for f in fields(Frame)}
    (events,) = events_of(sim.world, (frame,), paths)
    _same(events, terminal(sim.world, after, (frame,), paths).events[0])


def test_a_world_without_accelerations_carries_none_and_a_game_does() -> None:
    spec = load_spec(TREES)
    sim, game = BatchedSim(spec, 2, 0), BatchedGame(spec, 2, 0)
    assert not sim.world.accelerations and game.world.accelerations
    sim.reset()
    game.reset()
    action = np.zeros((2, sim.action_size))
    sim.step(action)
    game.step({game.agents[0]: action})
    assert sim.current_frame.body.acceleration is None
    assert game.frames[0].body.acceleration is not None


def test_a_partial_reset_derives_the_reset_envs_bodies_only_with_the_same_numbers() -> None:
    """After a partial reset the frame comes from the last one (Dynamics.body_rows)."""
    sim = BatchedSim(load_spec(TREES), 4, 5)
    sim.reset()
    rng = np.random.default_rng(1)
    for t in range(12):
        sim.step(rng.uniform(-1, 1, (4, sim.action_size)))
        mask = np.arange(4) == t % 4
        sim.reset(mask)
        assert sim.world_state is not None
        (full,) = frames_of(sim.world, sim.world_state)
        _same(sim.current_frame, full)
