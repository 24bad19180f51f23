"""Real outside clients use uavspec envs as they are: Stable-Baselines3 and gymnasium's tools."""

from __future__ import annotations

import numpy as np
import pytest

import uavspec

sb3 = pytest.importorskip("stable_baselines3")


def test_stable_baselines3_ppo_trains_on_make_env_without_our_wrappers() -> None:
    env = uavspec.make_env("specs/quickstart.yaml", seed=0)
    model = sb3.PPO("MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=512)
    obs, _ = env.reset(seed=1)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(action.astype(np.float32))
    _, reward, *_ = env.step(action)
    assert np.isfinite(reward)


def test_stable_baselines3_env_checker_accepts_make_env() -> None:
    from stable_baselines3.common.env_checker import check_env

    check_env(uavspec.make_env("specs/sujecki2026/trees.yaml", seed=0), warn=False)
