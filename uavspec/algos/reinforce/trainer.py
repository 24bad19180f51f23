"""REINFORCE (Williams 1992): whole episodes, Monte-Carlo returns, one gradient step.

Per iteration: reset the N envs, run one episode in each (masking steps after its end, at
most ``max_steps``), ``G_t = Σ_k γ^k r_{t+k}``, advantage ``A_t = G_t - b``, loss
``-mean(log π(a_t|s_t) A_t)`` over the valid steps; a value baseline regresses ``V(s_t)`` on
``G_t``. The policy std follows the exploration schedule (or is learned, ``std_schedule:
learned``). The log-probability is that of the sampled (unclamped) Gaussian action; only the
action sent to the env is clamped to [-1, 1] (as PPO), so the gradient is unbiased.

Per update it logs the policy-gradient norm (before clipping) and, with ``log_grad_variance``
and >= 2 episodes, the variance of the batch gradient over the per-episode estimates and its
signal-to-noise ratio (:mod:`uavspec.algos.common.gradients`).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from uavspec.algos.common.distributions import gaussian_log_prob
from uavspec.algos.common.gradients import mean_gradient_variance, per_group_gradients
from uavspec.algos.common.nets import GaussianActor, ValueCritic, adam
from uavspec.algos.common.returns import discounted_returns
from uavspec.algos.common.schedules import scheduled_value
from uavspec.algos.common.trainer import BaseTrainer
from uavspec.algos.reinforce.config import ReinforceConfig


class Trainer(BaseTrainer):
    config: ReinforceConfig
    actor: GaussianActor
    steps_in_games = False

    def build(self) -> None:
        c, g = self.config, self.gens.init
        self.actor = GaussianActor(
            self.obs_size,
            self.act_size,
            c.actor.hidden,
            c.actor.activation,
            generator=g,
            log_std_init=float(np.log(c.std)),
            learn_std=self.learns_std,
        ).to(self.device)
        self.optimizer = adam(list(self.actor.parameters()), c.learning_rate)
        self.critic: ValueCritic | None = None
        if c.baseline == "value":
            self.critic = ValueCritic(
                self.obs_size, c.critic.hidden, c.critic.activation, generator=g
            ).to(self.device)
            self.value_optimizer = adam(list(self.critic.parameters()), c.value_lr)
        t, n = c.max_steps, self.num_envs
        self.obs_buf = np.zeros((t, n, self.obs_size), dtype=np.float32)
        self.act_buf = np.zeros((t, n, self.act_size), dtype=np.float32)
        self.rew_buf = np.zeros((t, n), dtype=np.float64)
        self.done_buf = np.zeros((t, n), dtype=bool)
        self.valid = np.zeros((t, n), dtype=bool)

    @property
    def learns_std(self) -> bool:
        return self.config.std_schedule == "learned"

    def modules(self) -> dict[str, nn.Module]:
        return {"actor": self.actor, **({"critic": self.critic} if self.critic else {})}

    def actor_spec(self) -> dict[str, Any]:
        a = self.config.actor
        return {
            "type": "gaussian",
            "obs_size": self.obs_size,
            "act_size": self.act_size,
            "hidden": list(a.hidden),
            "activation": a.activation,
            "learn_std": self.learns_std,
        }

    def load_initial(self, path: Path) -> None:
        """As the base trainer; a learned std restarts at this stage's ``std`` (each stage
        sets its exploration, as the paper's tables do per test)."""
        super().load_initial(path)
        if self.learns_std:
            with torch.no_grad():
                self.actor.log_std.fill_(float(np.log(self.config.std)))

    def budget_reached(self) -> bool:
        episodes = self.config.num_episodes
        return super().budget_reached() or (
            episodes is not None and self.tracker.episodes >= episodes
        )

    def progress_fraction(self) -> float:
        fraction = self.global_step / self.total_timesteps
        if self.config.num_episodes is not None:
            fraction = max(fraction, self.tracker.episodes / self.config.num_episodes)
        return fraction

    def iteration(self) -> dict[str, float]:
        c = self.config
        if c.std_schedule == "learned":
            std = float(self.actor.log_std.detach().exp().mean())  # before this update
        else:
            std = scheduled_value(c.std_schedule, c.std, c.std_final, self.progress_fraction())
            self.actor.log_std.fill_(float(np.log(std)))
        if self.iteration_index > 0:  # every iteration starts fresh episodes
            obs, _ = self.env.reset()
            self.tracker.discard_running()
            self.obs = self.observe(obs)
        t0 = time.perf_counter()
        steps = self.rollout()
        t1 = time.perf_counter()
        returns = discounted_returns(self.rew_buf[:steps], self.done_buf[:steps], c.gamma)
        metrics = self.update(steps, returns)
        metrics["losses/std"] = std
        metrics["perf/rollout_s"] = t1 - t0
        metrics["perf/update_s"] = time.perf_counter() - t1
        return metrics

    @torch.no_grad()
    def rollout(self) -> int:
        """One episode per env; returns the steps T run. ``done`` is forced at step T.

        The buffer keeps the raw Gaussian sample ``a = μ + σ ε``; the env gets it clamped."""
        alive = np.ones(self.num_envs, dtype=bool)
        self.valid[:] = False
        steps = 0
        for t in range(self.config.max_steps):
            mean, log_std = self.actor(self.tensor(self.obs))
            noise = torch.randn(mean.shape, generator=self.gens.actions, device=self.device)
            self.obs_buf[t] = self.obs
            self.act_buf[t] = (mean + log_std.exp() * noise).cpu().numpy()
            env_action = np.clip(self.act_buf[t], -1.0, 1.0)
            next_obs, rewards, terminated, truncated, _ = self.step_env(env_action)
            self.valid[t] = alive
            self.rew_buf[t] = np.where(alive, rewards, 0.0)
            self.done_buf[t] = terminated | truncated
            alive &= ~self.done_buf[t]
            self.obs = self.observe(next_obs)
            steps = t + 1
            if not alive.any():
                break
        self.done_buf[steps - 1] = True  # episodes cut at max_steps end here
        return steps

    def update(self, steps: int, returns: np.ndarray) -> dict[str, float]:
        c = self.config
        valid = torch.as_tensor(self.valid[:steps].reshape(-1), device=self.device)
        obs = self.tensor(self.obs_buf[:steps].reshape(-1, self.obs_size))[valid]
        actions = self.tensor(self.act_buf[:steps].reshape(-1, self.act_size))[valid]
        g = self.tensor(returns.reshape(-1))[valid]
        metrics: dict[str, float] = {}
        if c.baseline == "none":
            advantages = g
        elif c.baseline == "mean":
            advantages = g - g.mean()
        else:
            assert self.critic is not None  # built for baseline == "value"
            values = self.critic(obs)
            value_loss = 0.5 * ((values - g) ** 2).mean()
            self.value_optimizer.zero_grad()
            value_loss.backward()
            nn.utils.clip_grad_norm_(self.critic.parameters(), c.max_grad_norm)
            self.value_optimizer.step()
            advantages = g - values.detach()
            metrics["losses/value_loss"] = float(value_loss.detach())
        if c.norm_adv:
            advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        mean, log_std = self.actor(obs)
        terms = -(gaussian_log_prob(actions, mean, log_std) * advantages)
        policy_loss = terms.mean()
        if c.log_grad_variance and self.num_envs >= 2:
            metrics.update(self.gradient_noise(terms, steps, valid))
        self.optimizer.zero_grad()
        policy_loss.backward()
        norm = nn.utils.clip_grad_norm_(self.actor.parameters(), c.max_grad_norm)
        self.optimizer.step()
        metrics["losses/grad_norm"] = float(norm)
        metrics["losses/policy_loss"] = float(policy_loss.detach())
        metrics["losses/mean_return"] = float(g.mean())
        return metrics

    def gradient_noise(
        self, terms: torch.Tensor, steps: int, valid: torch.Tensor
    ) -> dict[str, float]:
        """``losses/grad_variance`` and ``losses/grad_snr`` of the policy gradient.

        Episode ``i`` (env ``i``) gives ``h_i = ∇ (N / T) Σ_{t in i} terms_t`` (``T`` valid
        steps in all), so that the batch gradient ``∇ mean(terms)`` is ``mean_i h_i``."""
        n = self.num_envs
        episode = torch.arange(n, device=self.device).repeat(steps)[valid]
        params = [p for p in self.actor.parameters() if p.requires_grad]
        h = per_group_gradients(terms * (n / terms.shape[0]), episode, n, params)
        variance, snr = mean_gradient_variance(h)
        out = {"losses/grad_variance": variance}
        if np.isfinite(snr):
            out["losses/grad_snr"] = snr
        return out
