"""PPO, in the paper's order: rollout, GAE, flatten, minibatch epochs, log.

Follows CleanRL's ``ppo_continuous_action.py``, plus bootstrapping at truncation from
``V(final_obs)``, optional dual-clip, and normalisation done in the trainer (so the
observation statistics travel with the checkpoint).

Besides CleanRL's losses, every update logs ``losses/dual_clip_fraction`` (the share of
samples whose loss the dual-clip bound sets; 0 without one), ``losses/policy_loss_var`` (the
population variance of the policy loss over the update's minibatches, every epoch: the
smoothness Song et al. 2023's Fig. 4 compares) and ``losses/unordinary_fraction``, the
update's sampling diversity k (Song et al. 2023, Definitions 2-3): the share of unordinary
samples (``A < 0`` and ``r ∉ (1-ε, 1+ε)``) over every minibatch of the update's *last* epoch
run (the ratio the loss used, before that minibatch's step; ``A`` the advantage the loss
used, normalised per minibatch with ``norm_adv``). The last epoch is the one whose ratios
have moved furthest from the rollout policy; the first epoch's first minibatch has ``r = 1``.
The last update's k is also :attr:`Trainer.last_diversity` (None before the first update),
for a self-play archive to read.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import torch
from torch import nn

from uavspec.algos.common.buffers import RolloutBuffer
from uavspec.algos.common.distributions import gaussian_entropy, gaussian_log_prob
from uavspec.algos.common.episodes import final_observations
from uavspec.algos.common.losses import (
    dual_clip_active,
    ppo_policy_loss,
    ppo_value_loss,
    unordinary_samples,
)
from uavspec.algos.common.nets import GaussianActor, ValueCritic, adam
from uavspec.algos.common.normalize import RewardNormalizer
from uavspec.algos.common.returns import explained_variance, gae, next_values
from uavspec.algos.common.trainer import BaseTrainer
from uavspec.algos.ppo.config import PPOConfig


class Trainer(BaseTrainer):
    config: PPOConfig
    actor: GaussianActor

    def build(self) -> None:
        c, g = self.config, self.gens.init
        self.actor = GaussianActor(
            self.obs_size,
            self.act_size,
            c.actor.hidden,
            c.actor.activation,
            generator=g,
            log_std_init=c.log_std_init,
        ).to(self.device)
        self.critic = ValueCritic(
            self.obs_size, c.critic.hidden, c.critic.activation, generator=g
        ).to(self.device)
        params = [*self.actor.parameters(), *self.critic.parameters()]
        self.optimizer = adam(params, c.learning_rate, eps=1e-5)
        self.buffer = RolloutBuffer(c.num_steps, self.num_envs, self.obs_size, self.act_size)
        self.reward_normalizer = (
            RewardNormalizer(self.num_envs, c.gamma, c.reward_clip) if c.normalize_reward else None
        )
        self.num_iterations = math.ceil(self.total_timesteps / c.batch_size)
        self.step_in_rollout = 0
        self.updates = 0
        self.last_diversity: float | None = None

    def modules(self) -> dict[str, nn.Module]:
        return {"actor": self.actor, "critic": self.critic}

    def actor_spec(self) -> dict[str, Any]:
        a = self.config.actor
        return {
            "type": "gaussian",
            "obs_size": self.obs_size,
            "act_size": self.act_size,
            "hidden": list(a.hidden),
            "activation": a.activation,
        }

    def iteration(self) -> dict[str, float]:
        t0 = time.perf_counter()
        while not self.ready():
            self.record(*self.step_env(self.act(self.obs)))
        t1 = time.perf_counter()
        metrics = self.learn()
        metrics["perf/rollout_s"] = t1 - t0
        metrics["perf/update_s"] = time.perf_counter() - t1
        return metrics

    # --- the step interface (one-agent loop above; a game's coordinator for roles) -------

    @torch.no_grad()
    def act(self, obs: np.ndarray) -> np.ndarray:
        """Sample actions (N, A) for the networks' observations ``obs`` and buffer step ``t``'s
        observation, action, log-probability and value."""
        b, t = self.buffer, self.step_in_rollout
        x = self.tensor(obs)
        mean, log_std = self.actor(x)
        action = mean + log_std.exp() * torch.randn(
            mean.shape, generator=self.gens.actions, device=self.device
        )
        b.obs[t] = obs
        b.actions[t] = action.cpu().numpy()
        b.logprobs[t] = gaussian_log_prob(action, mean, log_std).cpu().numpy()
        b.values[t] = self.critic(x).cpu().numpy()
        return b.actions[t]

    @torch.no_grad()
    def record(
        self,
        next_obs: np.ndarray,
        rewards: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
        infos: dict[str, Any],
        valid: np.ndarray | None = None,
    ) -> None:
        """Buffer the step's rewards and ends (``V(final_obs)`` where truncated) and which rows
        played it (``valid``; all when None), and move on to ``next_obs`` (raw, as the env
        returns them)."""
        b, t = self.buffer, self.step_in_rollout
        b.valid[t] = True if valid is None else valid
        dones = terminated | truncated
        if self.reward_normalizer is not None:
            rewards = self.reward_normalizer(rewards, dones)
        b.rewards[t], b.terminated[t], b.dones[t] = rewards, terminated, dones
        b.final_values[t] = 0.0
        if truncated.any():
            final = self.observe(final_observations(next_obs, infos)[truncated], False)
            b.final_values[t, truncated] = self.critic(self.tensor(final)).cpu().numpy()
        self.obs = self.observe(next_obs)
        self.step_in_rollout += 1

    def ready(self) -> bool:
        """The buffer holds ``num_steps`` steps of every env."""
        return self.step_in_rollout == self.config.num_steps

    def learn(self) -> dict[str, float]:
        """GAE over the full buffer (bootstrapped from ``V(s_T)``) and the update epochs."""
        c, b = self.config, self.buffer
        if c.anneal_lr:
            fraction = 1.0 - self.updates / self.num_iterations
            self.optimizer.param_groups[0]["lr"] = fraction * c.learning_rate
        with torch.no_grad():
            last_values = self.critic(self.tensor(self.obs)).cpu().numpy()
        nv = next_values(b.values, last_values, b.final_values, b.dones)
        advantages = gae(b.rewards, b.values, nv, b.terminated, b.dones, c.gamma, c.gae_lambda)
        returns = advantages + b.values
        metrics = self.update(advantages, returns)
        metrics["losses/explained_variance"] = explained_variance(b.values, returns)
        metrics["charts/learning_rate"] = float(self.optimizer.param_groups[0]["lr"])
        self.step_in_rollout = 0
        self.updates += 1
        return metrics

    def _minibatches(self) -> list[torch.Tensor]:
        """One epoch's shuffled minibatch indices into the flattened batch: every sample, or
        only the valid ones when some row sat a step out (the same number of minibatches)."""
        c, valid = self.config, self.buffer.valid
        if valid.all():
            order = torch.randperm(c.batch_size, generator=self.gens.minibatch, device=self.device)
            size = c.minibatch_size
        else:
            rows = torch.as_tensor(np.flatnonzero(valid.reshape(-1)), device=self.device)
            shuffle = torch.randperm(
                rows.shape[0], generator=self.gens.minibatch, device=self.device
            )
            order, size = rows[shuffle], max(1, rows.shape[0] // c.num_minibatches)
        return [order[s : s + size] for s in range(0, order.shape[0] - size + 1, size)]

    def _ratio_stats(
        self, ratio: torch.Tensor, logratio: torch.Tensor, adv: torch.Tensor
    ) -> dict[str, torch.Tensor]:
        """A minibatch's approximate KL (CleanRL's ``(r - 1) - log r``), clip fraction and
        dual-clip fraction, from the ratios and advantages its loss used."""
        c = self.config
        return {
            "losses/approx_kl": ((ratio - 1) - logratio).mean(),
            "losses/clipfrac": ((ratio - 1.0).abs() > c.clip_coef).float().mean(),
            "losses/dual_clip_fraction": dual_clip_active(ratio, adv, c.dual_clip).float().mean(),
        }

    def update(self, advantages: np.ndarray, returns: np.ndarray) -> dict[str, float]:
        """``update_epochs`` passes of shuffled minibatches over the flattened batch (its valid
        samples: a game's dead agents' rows are left out)."""
        c, b = self.config, self.buffer
        obs = self.tensor(b.obs.reshape(-1, self.obs_size))
        actions = self.tensor(b.actions.reshape(-1, self.act_size))
        old_logprobs = self.tensor(b.logprobs.reshape(-1))
        old_values = self.tensor(b.values.reshape(-1))
        adv_all = self.tensor(advantages.reshape(-1))
        ret_all = self.tensor(returns.reshape(-1))
        sums: dict[str, torch.Tensor] = {}
        count = 0
        approx_kl = torch.zeros(())
        policy_losses: list[torch.Tensor] = []
        for _ in range(c.update_epochs):
            unordinary, seen = torch.zeros((), device=self.device), 0
            for mb in self._minibatches():
                mean, log_std = self.actor(obs[mb])
                logratio = gaussian_log_prob(actions[mb], mean, log_std) - old_logprobs[mb]
                ratio = logratio.exp()
                adv = adv_all[mb]
                if c.norm_adv:
                    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
                pg_loss = ppo_policy_loss(ratio, adv, c.clip_coef, c.dual_clip).mean()
                values = self.critic(obs[mb])
                clip_v = c.clip_coef if c.clip_vloss else None
                v_loss = ppo_value_loss(values, old_values[mb], ret_all[mb], clip_v)
                entropy = gaussian_entropy(log_std).mean()
                loss = pg_loss - c.ent_coef * entropy + c.vf_coef * v_loss
                self.optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(
                    [*self.actor.parameters(), *self.critic.parameters()], c.max_grad_norm
                )
                self.optimizer.step()
                stats = self._ratio_stats(ratio.detach(), logratio.detach(), adv)
                approx_kl = stats["losses/approx_kl"]
                unordinary += unordinary_samples(ratio.detach(), adv, c.clip_coef).sum()
                seen += int(mb.shape[0])
                policy_losses.append(pg_loss.detach())
                step_metrics = {
                    "losses/policy_loss": pg_loss.detach(),
                    "losses/value_loss": v_loss.detach(),
                    "losses/entropy": entropy.detach(),
                    **stats,
                }
                for name, value in step_metrics.items():
                    sums[name] = sums.get(name, torch.zeros((), device=self.device)) + value
                count += 1
            if c.target_kl is not None and float(approx_kl) > c.target_kl:
                break
        metrics = {name: float(total) / count for name, total in sums.items()}
        self.last_diversity = float(unordinary) / max(seen, 1)
        metrics["losses/unordinary_fraction"] = self.last_diversity
        metrics["losses/policy_loss_var"] = float(torch.stack(policy_losses).var(correction=0))
        metrics["losses/std"] = float(self.actor.log_std.detach().exp().mean())
        return metrics
