"""DDPG, after CleanRL's ``ddpg_continuous_action.py``: a deterministic tanh actor explored
with Gaussian noise, one critic, Polyak-averaged targets for both, delayed actor updates.

Critic target: ``y = s r + γ (1 - terminated) Q'(s', μ'(s'))``; actor loss ``-E[Q(s, μ(s))]``.
Behaviour: ``a = clip(μ(s) + N(0, σ²), -1, 1)`` with ``σ = exploration_noise``.
"""

from __future__ import annotations

import copy
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn

from uavspec.algos.common.nets import (
    DeterministicActor,
    QCritic,
    adam,
    frozen,
    polyak_update,
)
from uavspec.algos.common.off_policy import OffPolicyTrainer
from uavspec.algos.ddpg.config import DDPGConfig


class Trainer(OffPolicyTrainer):
    config: DDPGConfig
    actor: DeterministicActor

    def build(self) -> None:
        c, g = self.config, self.gens.init
        self.actor = DeterministicActor(
            self.obs_size, self.act_size, c.actor.hidden, c.actor.activation, generator=g
        ).to(self.device)
        self.qf = QCritic(
            self.obs_size, self.act_size, c.critic.hidden, c.critic.activation, generator=g
        ).to(self.device)
        self.actor_target, self.qf_target = copy.deepcopy(self.actor), copy.deepcopy(self.qf)
        self.actor_optimizer = adam(list(self.actor.parameters()), c.policy_lr)
        self.q_optimizer = adam(list(self.qf.parameters()), c.q_lr)
        self.build_replay()

    def modules(self) -> dict[str, nn.Module]:
        return {
            "actor": self.actor,
            "qf": self.qf,
            "actor_target": self.actor_target,
            "qf_target": self.qf_target,
        }

    def actor_spec(self) -> dict[str, Any]:
        a = self.config.actor
        return {
            "type": "deterministic",
            "obs_size": self.obs_size,
            "act_size": self.act_size,
            "hidden": list(a.hidden),
            "activation": a.activation,
        }

    def explore(self, obs: torch.Tensor) -> torch.Tensor:
        action = self.actor(obs)
        noise = torch.randn(action.shape, generator=self.gens.actions, device=self.device)
        return (action + self.config.exploration_noise * noise).clamp(-1.0, 1.0)

    def update(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        c = self.config
        with torch.no_grad():
            q_next = self.qf_target(batch["next_obs"], self.actor_target(batch["next_obs"]))
            target = (
                c.reward_scale * batch["rewards"] + c.gamma * (1.0 - batch["terminated"]) * q_next
            )
        q = self.qf(batch["obs"], batch["actions"])
        qf_loss = F.mse_loss(q, target)
        self.q_optimizer.zero_grad()
        qf_loss.backward()
        self.q_optimizer.step()
        metrics = {"losses/value_loss": qf_loss.detach(), "losses/qf_values": q.mean().detach()}
        if self.updates % c.policy_frequency == 0:
            with frozen(self.qf):
                actor_loss = -self.qf(batch["obs"], self.actor(batch["obs"])).mean()
            self.actor_optimizer.zero_grad()
            actor_loss.backward()
            self.actor_optimizer.step()
            metrics["losses/policy_loss"] = actor_loss.detach()
            polyak_update(self.actor_target, self.actor, c.tau)
            polyak_update(self.qf_target, self.qf, c.tau)
        return metrics
