"""Preallocated storage: the on-policy rollout (T, N, ...) and the off-policy replay ring."""

from __future__ import annotations

import numpy as np
import torch


class RolloutBuffer:
    """One rollout of ``T`` steps from ``N`` envs, filled in place step by step.

    ``final_values[t]`` holds ``V(final_obs_t)`` on truncated steps (0 elsewhere);
    ``valid[t]`` whether the row's agent played step ``t`` (a game's dead agent did not).
    """

    def __init__(self, num_steps: int, num_envs: int, obs_size: int, act_size: int) -> None:
        t, n = num_steps, num_envs
        self.obs = np.zeros((t, n, obs_size), dtype=np.float32)
        self.actions = np.zeros((t, n, act_size), dtype=np.float32)
        self.logprobs = np.zeros((t, n), dtype=np.float32)
        self.rewards = np.zeros((t, n), dtype=np.float64)
        self.values = np.zeros((t, n), dtype=np.float64)
        self.final_values = np.zeros((t, n), dtype=np.float64)
        self.terminated = np.zeros((t, n), dtype=bool)
        self.dones = np.zeros((t, n), dtype=bool)
        self.valid = np.ones((t, n), dtype=bool)


class ReplayBuffer:
    """A ring of the last ``capacity`` transitions ``(s, a, r, s', terminated)``.

    ``s'`` is the true next observation (``final_obs`` on a done step); ``terminated`` only
    (not truncation) stops the bootstrap.
    """

    def __init__(self, capacity: int, obs_size: int, act_size: int, device: torch.device) -> None:
        self.capacity = capacity
        self.device = device
        self.obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.next_obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.actions = np.zeros((capacity, act_size), dtype=np.float32)
        self.rewards = np.zeros(capacity, dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=np.float32)
        self.position = 0
        self.size = 0

    def add(
        self,
        obs: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_obs: np.ndarray,
        terminated: np.ndarray,
    ) -> None:
        """Store a batch of N transitions (arrays shaped (N, ...)), overwriting the oldest."""
        index = (self.position + np.arange(obs.shape[0])) % self.capacity
        self.obs[index] = obs
        self.actions[index] = actions
        self.rewards[index] = rewards
        self.next_obs[index] = next_obs
        self.terminated[index] = terminated
        self.position = int(index[-1] + 1) % self.capacity
        self.size = min(self.size + obs.shape[0], self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator) -> dict[str, torch.Tensor]:
        """``batch_size`` transitions drawn uniformly with replacement, as tensors."""
        index = rng.integers(0, self.size, size=batch_size)
        return {
            name: torch.from_numpy(getattr(self, name)[index]).to(self.device)
            for name in ("obs", "actions", "rewards", "next_obs", "terminated")
        }
