"""BatchedFleet (seeds, reset by mask, rewards, statistics, outcomes), the PettingZoo view, the
game files and their loader."""

from __future__ import annotations

import warnings
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from uavspec.errors import SpecError
from uavspec.fleet.config import FleetGame
from uavspec.fleet.env import STATISTICS, BatchedFleet
from uavspec.fleet.loader import load_fleet_game
from uavspec.fleet.observe import sample_commands
from uavspec.fleet.parallel import FleetParallelEnv
from uavspec.fleet.types import FleetState

SPECS = Path(__file__).resolve().parents[2] / "specs" / "song2023"
SHORT = FleetGame(time_limit=600.0)  # 30 decision steps


def _run(env: BatchedFleet, steps: int, seed: int) -> list:
    rng = np.random.default_rng(seed)
    obs = env.reset()
    out = []
    for _ in range(steps):
        step = env.step({side: sample_commands(obs[side], rng) for side in obs})
        obs = step.observations
        out.append(step)
    return out


def _equal(a: FleetState, b: FleetState) -> bool:
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name)) for f in fields(a))


def test_the_same_seed_gives_identical_arrays() -> None:
    a, b = BatchedFleet(SHORT, 6, seed=3), BatchedFleet(SHORT, 6, seed=3)
    ra, rb = _run(a, 12, 0), _run(b, 12, 0)
    assert _equal(a.state, b.state)
    for x, y in zip(ra, rb, strict=True):
        for side in ("red", "blue"):
            np.testing.assert_array_equal(x.rewards[side], y.rewards[side])
            np.testing.assert_array_equal(
                x.observations[side].entities, y.observations[side].entities
            )
    c = BatchedFleet(SHORT, 6, seed=4)
    _run(c, 12, 0)
    assert not np.array_equal(a.state.x, c.state.x)


def test_game_j_of_a_batch_is_the_game_with_first_game_j() -> None:
    batch, alone = BatchedFleet(SHORT, 3, seed=1), BatchedFleet(SHORT, 1, seed=1, first_game=2)
    rng = np.random.default_rng(0)
    ob = batch.reset()
    alone.reset()
    for _ in range(20):
        cb = {k: sample_commands(ob[k], rng) for k in ob}
        ob = batch.step(cb).observations
        alone.step({k: v[2:3] for k, v in cb.items()})
    for f in fields(FleetState):
        x, y = getattr(batch.state, f.name), getattr(alone.state, f.name)
        np.testing.assert_array_equal(x if f.name in ("kind", "role", "side") else x[2:3], y)


def test_random_games_end_at_the_time_limit_with_zero_sum_rewards_and_kills() -> None:
    env = BatchedFleet(SHORT, 16, seed=0)
    steps = _run(env, SHORT.decision_steps, 1)
    assert env.done.all() and (env.state.time == 600.0).all()
    last = steps[-1]
    assert (last.terminated["red"] & last.terminated["blue"]).all() and not last.truncated[
        "red"
    ].any()
    assert set(last.infos["outcome"]) <= {"time_limit", "carrier_sunk"}
    total = {side: sum(s.rewards[side] for s in steps) for side in ("red", "blue")}
    np.testing.assert_allclose(total["red"], -total["blue"])
    stats = last.infos["stats"]
    assert stats["units_destroyed"].sum(axis=0).min() > 0  # kills on both sides
    np.testing.assert_array_equal(
        stats["units_destroyed"], stats["fighters_lost"][:, ::-1] + stats["ships_lost"][:, ::-1]
    )
    # rewards: the score difference scaled, plus win / loss at the end
    w = env.state.winner
    outcome = np.select([w == 0, w == 1], [1.0, -1.0], 0.0)
    diff = env.state.score[:, 0] - env.state.score[:, 1]
    np.testing.assert_allclose(total["red"], 1e-3 * diff + outcome)
    np.testing.assert_array_equal(last.infos["winner"], np.array(["red", "blue", "draw"])[w])


def test_reset_by_mask_resets_only_those_games() -> None:
    env = BatchedFleet(SHORT, 4, seed=2)
    _run(env, 5, 0)
    before = env.state
    stats = {k: v.copy() for k, v in env.stats.items()}
    mask = np.array([False, True, False, True])
    env.reset(mask)
    assert (env.state.time == np.where(mask, 0.0, before.time)).all()
    np.testing.assert_array_equal(env.state.x[~mask], before.x[~mask])
    assert not np.array_equal(env.state.x[mask], before.x[mask])
    for k in STATISTICS:
        np.testing.assert_array_equal(env.stats[k][~mask], stats[k][~mask])
        assert (env.stats[k][mask] == 0).all()
    with pytest.raises(KeyError, match="both sides"):
        env.step({"red": np.zeros((4, 3), np.int64)})


def test_parallel_api_test_passes() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(FleetParallelEnv(FleetGame(time_limit=400.0), seed=0), num_cycles=50)


def test_the_parallel_env_gives_the_batched_numbers() -> None:
    env = FleetParallelEnv(SHORT, seed=9)
    batch = BatchedFleet(SHORT, 1, seed=9)
    obs, _ = env.reset()
    batch.reset()
    for agent in env.agents:
        assert env.observation_space(agent).contains(obs[agent])
    for _ in range(SHORT.decision_steps):
        actions = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, terms, _, infos = env.step(actions)
        out = batch.step({a: np.asarray(v).reshape(1, 3) for a, v in actions.items()})
        for a in ("red", "blue"):
            np.testing.assert_array_equal(obs[a]["entities"], out.observations[a].entities[0])
            assert rewards[a] == out.rewards[a][0]
    assert env.agents == [] and terms == {"red": True, "blue": True}
    assert infos["red"]["score"] == -infos["blue"]["score"]


def test_the_game_files_load() -> None:
    small, full = (
        load_fleet_game(SPECS / "game_small.yaml"),
        load_fleet_game(SPECS / "game_full.yaml"),
    )
    assert small == FleetGame()
    assert full.side.units == 19 and full.side.fighters.air_to_air == 8


def test_loader_errors_name_file_line_and_key(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(
        "substeps: 2\nside:\n  destroyers: -1\n  fighterz: 3\nfighter:\n  speed_low: 500\n"
    )
    with pytest.raises(SpecError) as error:
        load_fleet_game(path)
    text = str(error.value)
    assert f"{path}:3:15: side.destroyers: must be >= 0, got -1" in text
    assert f"{path}:4:3: side.fighterz: unknown key 'fighterz'; did you mean 'fighters'?" in text
    path.write_text("fighter:\n  speed_low: 500\n")
    with pytest.raises(SpecError, match=r"bad.yaml:1:1: .*speed_low must be <= fighter.speed_max"):
        load_fleet_game(path)
