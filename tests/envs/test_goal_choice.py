"""Tuple actions (goal_choice): the spaces, the heading the chosen goal commands (by hand), the
flat and tuple forms, the ParallelEnv against the batched game, a theta shared per game, and
the airstrike's shared reward terms."""

from __future__ import annotations

import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from uavspec.envs.game import BatchedGame
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.envs.parallel import UavParallelEnv
from uavspec.sim.goals import point_behind
from uavspec.spec.loader import load_spec

AIRSTRIKE = Path(__file__).resolve().parents[2] / "specs" / "kallstrom2020" / "airstrike.yaml"


@pytest.fixture(scope="module")
def spec():  # type: ignore[no-untyped-def]
    return load_spec(AIRSTRIKE, several_agents=True)


def test_a_goal_choice_is_a_tuple_of_its_goals_and_the_other_channels(spec) -> None:  # type: ignore[no-untyped-def]
    env = UavParallelEnv(spec)
    strike, escort = env.action_space("strike"), env.action_space("escort")
    assert isinstance(strike, gymnasium.spaces.Tuple) and isinstance(escort, gymnasium.spaces.Tuple)
    assert strike[0] == gymnasium.spaces.Discrete(2) and escort[0] == gymnasium.spaces.Discrete(3)
    assert strike[1] == gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float32)  # speed only
    game = BatchedGame(spec, 1, 0)
    assert game.spaces["escort"].goals == ("p_ref", "strike", "target")
    assert game.spaces["escort"].box_names == ("speed",)
    assert game.spaces["escort"].action_size == 2  # the flat form: goal index, speed


def test_the_chosen_goal_commands_the_heading_towards_it(spec) -> None:  # type: ignore[no-untyped-def]
    game = BatchedGame(spec, 4, seed=3)
    game.reset()
    p = game.positions()
    target = game.state.target
    goals = np.array([0, 1, 2, 0])  # escort: p_ref, strike, target, p_ref
    speed = np.array([-1.0, 0.0, 1.0, 0.5])
    game.step({"strike": (np.array([0, 1, 0, 1]), np.zeros((4, 1))), "escort": (goals, speed)})
    p_ref = point_behind(p["strike"], target, 5000.0)
    points = np.stack([p_ref, p["strike"], target], axis=1)[np.arange(4), goals]
    d = points - p["escort"]
    g, _ = game.world.place("escort")
    assert game.world.groups[g].size == 1  # its own group: its rows are the games
    applied = game.state.action[g]  # the dynamics' (heading, speed) flown
    np.testing.assert_allclose(applied[:, 0], np.arctan2(d[:, 1], d[:, 0]) / np.pi, atol=1e-12)
    np.testing.assert_array_equal(applied[:, 1], speed)  # the Box channel, as given
    s = game.world.place("strike")[0]
    d = np.where(np.array([0, 1, 0, 1])[:, None] == 0, target, p["escort"]) - p["strike"]
    np.testing.assert_allclose(
        game.state.action[s][:, 0], np.arctan2(d[:, 1], d[:, 0]) / np.pi, atol=1e-12
    )


def test_the_flat_and_the_tuple_form_give_the_same_game(spec) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(0)
    a, b = BatchedGame(spec, 8, seed=1), BatchedGame(spec, 8, seed=1)
    a.reset(), b.reset()
    for _ in range(5):
        k_s, k_e = rng.integers(0, 2, 8), rng.integers(0, 3, 8)
        v_s, v_e = rng.uniform(-1, 1, (8, 1)), rng.uniform(-1, 1, (8, 1))
        one = a.step({"strike": (k_s, v_s), "escort": (k_e, v_e)})
        flat = {"strike": np.c_[k_s, v_s], "escort": np.c_[k_e, v_e]}
        two = b.step(flat)
        for name in ("strike", "escort"):
            np.testing.assert_array_equal(one.observation[name], two.observation[name])
            np.testing.assert_array_equal(one.reward[name], two.reward[name])


@pytest.mark.parametrize("bad", [2.0, -1.0, 0.5])
def test_a_goal_index_outside_the_goals_is_refused(spec, bad: float) -> None:  # type: ignore[no-untyped-def]
    game = BatchedGame(spec, 1, seed=0)
    game.reset()
    with pytest.raises(ValueError, match="goal index of 'strike' must be an integer in"):
        game.step({"strike": np.array([[bad, 0.0]]), "escort": np.array([[0.0, 0.0]])})


def test_the_parallel_env_plays_the_batched_games_numbers(spec) -> None:  # type: ignore[no-untyped-def]
    env = UavParallelEnv(spec, seed=5)
    game = GameVectorEnv(spec, 1, seed=5)
    obs, _ = env.reset()
    batched, _ = game.reset()
    for t in range(20):
        actions = {"strike": (t % 2, np.array([0.3])), "escort": ((t // 3) % 3, np.array([-0.2]))}
        obs, rewards, *_ = env.step(actions)
        flat = {a: np.array([[k, *v]]) for a, (k, v) in actions.items()}
        batched, batched_rewards, *_ = game.step(flat)
        for a in ("strike", "escort"):
            np.testing.assert_array_equal(obs[a], batched[a][0])
            assert rewards[a] == batched_rewards[a][0]


def test_the_airstrike_passes_the_parallel_api_test(spec) -> None:  # type: ignore[no-untyped-def]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(UavParallelEnv(spec), num_cycles=100)


def test_theta_is_one_per_game_and_both_aircraft_observe_it(spec) -> None:  # type: ignore[no-untyped-def]
    game = BatchedGame(spec, 32, seed=2)
    obs = game.reset()
    theta = obs["strike"][:, -1]
    np.testing.assert_array_equal(theta, obs["escort"][:, -1])
    assert theta.min() >= 0.2 and theta.max() <= 0.8 and theta.std() > 0.1  # drawn per game
    mask = np.arange(32) % 2 == 0
    obs = game.reset(mask)
    np.testing.assert_array_equal(obs["strike"][:, -1], obs["escort"][:, -1])
    assert np.all(obs["strike"][~mask, -1] == theta[~mask])
    assert np.all(obs["strike"][mask, -1] != theta[mask])


def test_both_aircraft_earn_the_escorts_formation_and_alignment(spec) -> None:  # type: ignore[no-untyped-def]
    """The shared reward: the strike aircraft's terms read the escort (follower / by), and
    equal the escort's own reading of itself."""
    game = BatchedGame(spec, 16, seed=4)
    game.reset()
    rng = np.random.default_rng(1)
    for _ in range(30):
        step = game.step(
            {"strike": (rng.integers(0, 2, 16), rng.uniform(-1, 1, (16, 1))),
             "escort": (rng.integers(0, 3, 16), rng.uniform(-1, 1, (16, 1)))}
        )  # fmt: skip
        strike, escort = step.infos["strike"], step.infos["escort"]
        for term in ("form", "align", "time", "tgt"):
            np.testing.assert_array_equal(
                strike["reward_terms"][term], escort["reward_terms"][term]
            )
        np.testing.assert_array_equal(step.reward["strike"], step.reward["escort"])
        p = game.positions()
        d_ref = np.linalg.norm(
            p["escort"] - point_behind(p["strike"], game.state.target, 5e3), axis=1
        )
        np.testing.assert_allclose(strike["reward_terms"]["form"], -0.2 * d_ref / 1000.0)
        if game.done.any():
            game.reset(game.done)


class _Target:
    """A fixed policy of the strike aircraft: the target (goal 0) at Mach 0.8."""

    needs_view = False

    def act(self, obs: np.ndarray, deterministic: bool = True, view: object = None) -> np.ndarray:
        return np.zeros((obs.shape[0], 2), dtype=np.float32)


def test_one_agents_view_of_the_airstrike_takes_its_tuple(spec) -> None:  # type: ignore[no-untyped-def]
    from uavspec.envs.single_view import GameAgentEnv, GameAgentVectorEnv

    env = GameAgentEnv(spec, "escort", {"strike": _Target()}, seed=0)
    assert env.action_space == UavParallelEnv(spec).action_space("escort")
    env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(5):
        obs, *_ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
    venv = GameAgentVectorEnv(spec, "escort", {"strike": _Target()}, 4, seed=0)
    venv.reset(seed=0)
    venv.action_space.seed(0)
    obs, reward, *_ = venv.step(venv.action_space.sample())  # (MultiDiscrete, Box) batched
    assert obs.shape == (4, 22) and reward.shape == (4,)
