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

    def update(self, advantages: np.ndarray, returns: np.ndarray) -> dict[str, float]:
        """``update_epochs`` passes of shuffled minibatches over the flattened batch (its valid
        samples: a game's dead agents' rows are left out).

        The per-minibatch metrics stay on the device, one stacked row per minibatch, and are
        read once at the end; their sums are then taken in float32, minibatch by minibatch,
        as the running device scalars would (the same bits, one read instead of many)."""
        c, b = self.config, self.buffer
        obs = self.tensor(b.obs.reshape(-1, self.obs_size))
        actions = self.tensor(b.actions.reshape(-1, self.act_size))
        # (4, B): old log-probs, old values, advantages, returns; one gather per minibatch
        columns = np.stack(
            [
                b.logprobs.reshape(-1),
                b.values.reshape(-1),
                advantages.reshape(-1),
                returns.reshape(-1),
            ]
        )
        per_sample = self.tensor(columns)
        params = [*self.actor.parameters(), *self.critic.parameters()]
        clip_v = c.clip_coef if c.clip_vloss else None
        zero = torch.zeros((), device=self.device)
        rows: list[torch.Tensor] = []  # per minibatch: METRIC_NAMES, then its unordinary count
        policy_losses: list[torch.Tensor] = []
        last_epoch_start, seen = 0, 0
        for _ in range(c.update_epochs):
            last_epoch_start, seen = len(rows), 0
            approx_kl = zero
            for mb in self._minibatches():
                mb_obs = obs[mb]
                old_logprobs, old_values, adv, ret = per_sample[:, mb]
                mean, log_std = self.actor(mb_obs)
                logratio = gaussian_log_prob(actions[mb], mean, log_std) - old_logprobs
                ratio = logratio.exp()
                if c.norm_adv:
                    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
                pg_loss = ppo_policy_loss(ratio, adv, c.clip_coef, c.dual_clip).mean()
                values = self.critic(mb_obs)
                v_loss = ppo_value_loss(values, old_values, ret, clip_v)
                entropy = gaussian_entropy(log_std).mean()
                loss = pg_loss - c.ent_coef * entropy + c.vf_coef * v_loss
                self.optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(params, c.max_grad_norm)
                self.optimizer.step()
                ratio, logratio = ratio.detach(), logratio.detach()
                approx_kl = ((ratio - 1) - logratio).mean()
                clipfrac = ((ratio - 1.0).abs() > c.clip_coef).float().mean()
                if c.dual_clip is None:
                    dual = zero  # dual_clip_active is all False: its mean is 0
                else:
                    dual = dual_clip_active(ratio, adv, c.dual_clip).float().mean()
                unordinary = unordinary_samples(ratio, adv, c.clip_coef).sum()
                pg_loss = pg_loss.detach()
                policy_losses.append(pg_loss)
                rows.append(
                    torch.stack(
                        [
                            pg_loss,
                            v_loss.detach(),
                            entropy.detach(),
                            approx_kl,
                            clipfrac,
                            dual,
                            unordinary.to(zero.dtype),
                        ]
                    )
                )
                seen += int(mb.shape[0])
            if c.target_kl is not None and float(approx_kl) > c.target_kl:
                break
        table = torch.stack(rows).cpu().numpy()  # (minibatches, 7) float32, the one read
        sums = _float32_sums(table)
        metrics = {name: float(sums[i]) / len(rows) for i, name in enumerate(METRIC_NAMES)}
        unordinary_total = _float32_sums(table[last_epoch_start:, len(METRIC_NAMES)])
        self.last_diversity = float(unordinary_total) / max(seen, 1)
        metrics["losses/unordinary_fraction"] = self.last_diversity
        metrics["losses/policy_loss_var"] = float(torch.stack(policy_losses).var(correction=0))
        metrics["losses/std"] = float(self.actor.log_std.detach().exp().mean())
        return metrics


METRIC_NAMES = (
    "losses/policy_loss",
    "losses/value_loss",
    "losses/entropy",
    "losses/approx_kl",
    "losses/clipfrac",
    "losses/dual_clip_fraction",
)
"""The per-minibatch metrics :meth:`Trainer.update` averages over an update's minibatches."""


def _float32_sums(values: np.ndarray) -> np.ndarray:
    """Column sums of float32 ``values`` (rows, ...) in row order, ``((0 + v_0) + v_1) + ...``,
    each addition rounded to float32: what adding each row to a float32 zero on the device
    gives (IEEE additions, so the same bits on any device)."""
    total = np.zeros(values.shape[1:], dtype=np.float32)
    for row in values:
        total = total + row
    return total
