"""The gymnasium contract of compiled specs: check_env, determinism, autoreset, layout."""

from __future__ import annotations

from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import uavspec
from uavspec.envs.vector import UavVectorEnv
from uavspec.spec.loader import load_spec_data


def is_game(path: str | Path) -> bool:
    """A spec of several agents or with outcomes: the multi-agent game's, not a gymnasium env's
    (tests/envs/test_parallel_env.py checks those), or a fleet game's (tests/selfplay)."""
    data = load_spec_data(path)[0]
    return "scenario" not in data or "outcomes" in data or len(data["scenario"]["agents"]) > 1


SPECS = sorted(str(p) for p in Path("specs").rglob("*.yaml") if not is_game(p))


@pytest.mark.parametrize("path", SPECS)
def test_check_env_passes_for_every_spec(path: str) -> None:
    env = uavspec.make_env(path)
    check_env(env, skip_render_check=True)


def test_gymnasium_make_by_id() -> None:
    env = gymnasium.make(uavspec.ENV_ID, spec="specs/quickstart.yaml")
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert info["outcome"] == "running"


def _rollout(seed: int, steps: int = 60) -> tuple[np.ndarray, np.ndarray]:
    env = uavspec.make_vec_env("specs/quickstart.yaml", 8, seed=seed)
    obs, _ = env.reset()
    rng = np.random.default_rng(0)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape))
        observations.append(obs)
        rewards.append(reward)
    return np.stack(observations), np.stack(rewards)


def test_same_seed_gives_bit_identical_trajectories() -> None:
    obs_a, rew_a = _rollout(seed=5)
    obs_b, rew_b = _rollout(seed=5)
    np.testing.assert_array_equal(obs_a, obs_b)
    np.testing.assert_array_equal(rew_a, rew_b)


def test_different_seeds_give_different_trajectories() -> None:
    obs_a, _ = _rollout(seed=5)
    obs_c, _ = _rollout(seed=6)
    assert not np.array_equal(obs_a, obs_c)


def test_reward_terms_sum_to_reward() -> None:
    env = uavspec.make_vec_env("specs/quickstart.yaml", 16, seed=1)
    env.reset()
    rng = np.random.default_rng(1)
    for _ in range(40):
        _, reward, _, _, infos = env.step(rng.uniform(-1, 1, env.action_space.shape))
        total = sum(infos["reward_terms"].values())
        np.testing.assert_allclose(total, reward, rtol=1e-9, atol=1e-9)


def _run_until_done(env: UavVectorEnv) -> tuple[int, dict, np.ndarray]:
    rng = np.random.default_rng(2)
    for t in range(10_000):
        obs, _, term, trunc, infos = env.step(rng.uniform(-1, 1, env.action_space.shape))
        if (term | trunc).any():
            return t, infos, obs
    raise AssertionError("no episode ended")


def test_next_step_autoreset_ignores_action_and_pays_zero() -> None:
    env = uavspec.make_vec_env("specs/quickstart.yaml", 4, seed=2)
    env.reset()
    _, infos, _ = _run_until_done(env)
    done = infos["_episode"]
    assert set(infos["episode"]["outcome"][done]) <= {
        "success",
        "crash_ground",
        "crash_obstacle",
        "out_of_bounds",
        "timeout",
    }
    _, reward, term, trunc, _ = env.step(np.ones(env.action_space.shape))
    assert np.all(reward[done] == 0.0)
    assert not np.any(term[done] | trunc[done])


def test_same_step_autoreset_reports_final_obs() -> None:
    env = uavspec.make_vec_env(
        "specs/quickstart.yaml", 4, seed=2, autoreset_mode=AutoresetMode.SAME_STEP
    )
    env.reset()
    _, infos, obs = _run_until_done(env)
    done = infos["_final_obs"]
    assert done.any()
    assert not np.array_equal(infos["final_obs"][done], obs[done])


def test_observation_layout_covers_every_index_once() -> None:
    env = uavspec.make_env("specs/quickstart.yaml")
    covered = np.zeros(env.observation_space.shape[0], dtype=int)
    for _, where in env.observation_layout:
        covered[where] += 1
    np.testing.assert_array_equal(covered, 1)
