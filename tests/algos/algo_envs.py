"""Env factories of the trainer tests: gymnasium vector envs in SAME_STEP autoreset."""

from __future__ import annotations

import gymnasium as gym
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.wrappers.vector import RecordEpisodeStatistics


def make_pendulum(num_envs: int, seed: int, env_id: str = "Pendulum-v1") -> VectorEnv:
    env = gym.make_vec(
        env_id,
        num_envs=num_envs,
        vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": AutoresetMode.SAME_STEP},
    )
    return RecordEpisodeStatistics(env)
