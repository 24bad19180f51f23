"""The off-policy loop shared by SAC and DDPG: act, store, and train from replay.

One iteration covers ``log_every`` env steps (one metrics line). Each vector step stores N
transitions; after ``learning_starts`` env steps, every ``train_freq`` vector steps runs
``gradient_steps`` updates on minibatches sampled uniformly from the replay buffer.
"""

from __future__ import annotations

import math
import time
from abc import abstractmethod
from typing import Any

import numpy as np
import torch

from uavspec.algos.common.buffers import ReplayBuffer
from uavspec.algos.common.config import OffPolicyConfig
from uavspec.algos.common.episodes import final_observations
from uavspec.algos.common.trainer import BaseTrainer


class OffPolicyTrainer(BaseTrainer):
    config: OffPolicyConfig

    @abstractmethod
    def explore(self, obs: torch.Tensor) -> torch.Tensor:
        """Behaviour actions (N, A) in [-1, 1] once learning has started."""

    @abstractmethod
    def update(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """One gradient step on a replay minibatch; returns detached scalar losses."""

    def build_replay(self) -> None:
        c = self.config
        self.replay = ReplayBuffer(c.buffer_size, self.obs_size, self.act_size, self.device)
        self.vector_steps = 0
        self.updates = 0

    def iteration(self) -> dict[str, float]:
        c = self.config
        rollout_s = update_s = 0.0
        sums: dict[str, torch.Tensor] = {}
        count = 0
        for _ in range(math.ceil(c.log_every / self.num_envs)):
            if self.budget_reached():
                break
            t0 = time.perf_counter()
            self.record(*self.step_env(self.act(self.obs)))
            t1 = time.perf_counter()
            rollout_s += t1 - t0
            if self.ready():
                count += self.learn_into(sums)
            update_s += time.perf_counter() - t1
        metrics = {name: float(total) / count for name, total in sums.items()}
        metrics["perf/rollout_s"] = rollout_s
        metrics["perf/update_s"] = update_s
        return metrics

    # --- the step interface (one-agent loop above; a game's coordinator for roles) -------

    @torch.no_grad()
    def act(self, obs: np.ndarray) -> np.ndarray:
        """Behaviour actions (N, A) in [-1, 1]: uniform before ``learning_starts``, then
        ``explore``; the step's observations ``obs`` are kept for the replay."""
        if self.global_step < self.config.learning_starts:
            shape = (self.num_envs, self.act_size)
            action = torch.rand(shape, generator=self.gens.actions, device=self.device) * 2 - 1
        else:
            action = self.explore(self.tensor(obs))
        self.last_obs, self.last_action = obs, action.cpu().numpy()
        return self.last_action

    def record(
        self,
        next_obs: np.ndarray,
        rewards: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        infos: dict[str, Any],
        valid: np.ndarray | None = None,
    ) -> None:
        """Store the transitions (true next observations where episodes ended) of the
        ``valid`` rows (all when None) and move on to ``next_obs`` (raw, as the env returns
        them)."""
        real_next = self.observe(final_observations(next_obs, infos), update=False)
        if valid is None or valid.all():
            self.replay.add(self.last_obs, self.last_action, rewards, real_next, terminated)
        elif valid.any():
            self.replay.add(self.last_obs[valid], self.last_action[valid], rewards[valid],
                            real_next[valid], terminated[valid])  # fmt: skip
        self.obs = self.observe(next_obs)
        self.vector_steps += 1

    def ready(self) -> bool:
        """A training phase is due: past ``learning_starts``, every ``train_freq`` steps."""
        c = self.config
        return self.global_step > c.learning_starts and self.vector_steps % c.train_freq == 0

    def learn_into(self, sums: dict[str, torch.Tensor]) -> int:
        """``gradient_steps`` updates; adds their losses to ``sums``, returns how many."""
        c = self.config
        for _ in range(c.gradient_steps):
            batch = self.replay.sample(c.batch_size, self.gens.replay)
            for name, value in self.update(batch).items():
                sums[name] = sums.get(name, torch.zeros((), device=self.device)) + value
            self.updates += 1
        return c.gradient_steps

    def learn(self) -> dict[str, float]:
        """One training phase; its mean losses."""
        sums: dict[str, torch.Tensor] = {}
        count = self.learn_into(sums)
        return {name: float(total) / count for name, total in sums.items()}
