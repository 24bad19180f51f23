"""The PettingZoo ParallelEnv: the API contract on game specs, and the batched game's numbers."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from game_specs import SPECS, pursuit, three_agents
from pettingzoo.test import parallel_api_test

from uavspec.envs.game import BatchedGame
from uavspec.envs.parallel import UavParallelEnv
from uavspec.spec.loader import load_spec, load_spec_data


def _is_game(path: Path) -> bool:
    """A scenario spec of several agents or with outcomes (the fleet game's specs, without a
    scenario, have their own PettingZoo view: tests/fleet)."""
    data = load_spec_data(path)[0]
    return "scenario" in data and ("outcomes" in data or len(data["scenario"]["agents"]) > 1)


GAMES = sorted(p for p in SPECS.rglob("*.yaml") if _is_game(p))


def test_the_shipped_game_specs_are_found() -> None:
    assert {"pursuit_1v1.yaml", "planar_zones.yaml"} <= {p.name for p in GAMES}


@pytest.mark.parametrize("path", GAMES, ids=lambda p: p.name)
def test_every_shipped_game_spec_passes_the_api_test(path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(UavParallelEnv(load_spec(path, several_agents=True)), num_cycles=100)


@pytest.mark.parametrize("which", ["three", "three_short"])
def test_parallel_api_test_passes_on_a_spec_not_shipped(which: str, tmp_path: Path) -> None:
    # agents that leave at different steps; a short limit: the game's end
    spec = three_agents(tmp_path, {"termination.max_steps": 8} if which == "three_short" else None)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # PettingZoo's test only warns about dict keys
        parallel_api_test(UavParallelEnv(spec), num_cycles=250)


def test_agents_leave_when_their_episode_ends(tmp_path: Path) -> None:
    low = {"scenario.agents.1.spawn": {"kind": "fixed", "position": [10, 10, 0.6]}}
    env = UavParallelEnv(three_agents(tmp_path, low), seed=0)
    observations, infos = env.reset()
    assert env.agents == ["hunter", "blue_1", "blue_2"] == env.possible_agents
    assert infos["blue_1"]["team"] == "blue"
    for agent, obs in observations.items():
        assert env.observation_space(agent).contains(obs)
    down = {a: np.zeros(4, np.float32) for a in env.agents}
    down["blue_1"] = np.array([0, 0, -1, 0], np.float32)
    while "blue_1" in env.agents:
        _, rewards, terminations, _, infos = env.step(down)
    assert terminations["blue_1"] and infos["blue_1"]["event"] == "crash_ground"
    assert env.agents == ["hunter", "blue_2"]
    _, rewards, *_ = env.step({a: down[a] for a in env.agents})
    assert rewards.keys() == {"hunter", "blue_2"}
    with pytest.raises(KeyError, match="not in play"):
        env.step({"blue_1": down["blue_1"]})


def test_the_parallel_env_gives_the_batched_games_numbers() -> None:
    spec = pursuit()
    env, game = UavParallelEnv(spec, seed=7), BatchedGame(spec, 1, 7)
    first, _ = env.reset()
    want = game.reset()
    for agent in env.agents:
        np.testing.assert_array_equal(first[agent], want[agent][0])
    rng = np.random.default_rng(1)
    while env.agents:
        actions = {a: rng.uniform(-1, 1, 4).astype(np.float32) for a in env.possible_agents}
        obs, rewards, terminations, truncations, infos = env.step(
            {a: actions[a] for a in env.agents}
        )
        batched = game.step({a: actions[a][None].astype(np.float64) for a in actions})
        for agent in obs:
            np.testing.assert_array_equal(obs[agent], batched.observation[agent][0])
            assert rewards[agent] == batched.reward[agent][0]
            assert terminations[agent] == batched.terminated[agent][0]
            assert truncations[agent] == batched.truncated[agent][0]
            assert infos[agent]["outcome"] == batched.infos[agent]["outcome"][0]
    assert game.done.all()
    assert infos[next(iter(infos))]["outcome"] in ("capture", "escape", "eliminated", "all_ended")
