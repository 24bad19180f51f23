"""The off-policy loop shared by SAC and DDPG: act, store, and train from replay.

One iteration covers ``log_every`` env steps (one metrics line). Each vector step stores N
transitions; after ``learning_starts`` env steps, every ``train_freq`` vector steps runs
``gradient_steps`` updates on minibatches sampled uniformly from the replay buffer.
"""

from __future__ import annotations

import math
import time
from abc import abstractmethod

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
            self.collect_step()
            t1 = time.perf_counter()
            rollout_s += t1 - t0
            if self.global_step > c.learning_starts and self.vector_steps % c.train_freq == 0:
                for _ in range(c.gradient_steps):
                    batch = self.replay.sample(c.batch_size, self.gens.replay)
                    for name, value in self.update(batch).items():
                        sums[name] = sums.get(name, torch.zeros((), device=self.device)) + value
                    count += 1
                    self.updates += 1
            update_s += time.perf_counter() - t1
        metrics = {name: float(total) / count for name, total in sums.items()}
        metrics["perf/rollout_s"] = rollout_s
        metrics["perf/update_s"] = update_s
        return metrics

    @torch.no_grad()
    def collect_step(self) -> None:
        """One vector step: uniform actions before ``learning_starts``, then ``explore``."""
        if self.global_step < self.config.learning_starts:
            shape = (self.num_envs, self.act_size)
            action = torch.rand(shape, generator=self.gens.actions, device=self.device) * 2 - 1
        else:
            action = self.explore(self.tensor(self.obs))
        action_np = action.cpu().numpy()
        next_obs, rewards, terminated, _, infos = self.step_env(action_np)
        real_next = self.observe(final_observations(next_obs, infos), update=False)
        self.replay.add(self.obs, action_np, rewards, real_next, terminated)
        self.obs = self.observe(next_obs)
        self.vector_steps += 1
