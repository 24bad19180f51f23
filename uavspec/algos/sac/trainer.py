"""SAC, after CleanRL's ``sac_continuous_action.py``: twin Q with Polyak targets, a
tanh-squashed Gaussian actor (log-prob with the change-of-variables correction), delayed actor
updates and automatic entropy tuning. Rewards are multiplied by ``reward_scale`` in the target.

Critic target: ``y = s r + γ (1 - terminated) (min_i Q'_i(s', a') - α log π(a'|s'))``,
``a' ~ π(·|s')``; actor loss ``E[α log π(a|s) - min_i Q_i(s, a)]``;
temperature loss ``E[-log α (log π(a|s) + H_target)]``.

With ``value_network`` (SAC v1, Haarnoja et al. 2018, Algorithm 1): a state-value net V and its
Polyak target V' replace the target Q nets. Per gradient step, V first:
``V(s) -> min_i Q_i(s, a) - α log π(a|s)``, ``a ~ π(·|s)`` (a fresh sample, the target
detached), then ``Q_i(s, a) -> s r + γ (1 - terminated) V'(s')``, then the actor (as above) and
the Polyak update of V'. Both targets thus come from the parameters before the step.
"""

from __future__ import annotations

import copy
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn

from uavspec.algos.common.nets import (
    QCritic,
    SquashedGaussianActor,
    ValueCritic,
    adam,
    frozen,
    polyak_update,
)
from uavspec.algos.common.off_policy import OffPolicyTrainer
from uavspec.algos.sac.config import SACConfig


class Trainer(OffPolicyTrainer):
    config: SACConfig
    actor: SquashedGaussianActor

    def build(self) -> None:
        c, g = self.config, self.gens.init
        self.actor = SquashedGaussianActor(
            self.obs_size, self.act_size, c.actor.hidden, c.actor.activation, generator=g
        ).to(self.device)
        self.qf1, self.qf2 = (
            QCritic(
                self.obs_size, self.act_size, c.critic.hidden, c.critic.activation, generator=g
            ).to(self.device)
            for _ in range(2)
        )
        if c.value_network:
            self.vf = ValueCritic(
                self.obs_size, c.critic.hidden, c.critic.activation, generator=g
            ).to(self.device)
            self.vf_target = copy.deepcopy(self.vf)
            self.vf_optimizer = adam(list(self.vf.parameters()), c.value_lr or c.q_lr)
        else:
            self.qf1_target, self.qf2_target = copy.deepcopy(self.qf1), copy.deepcopy(self.qf2)
        self.q_optimizer = adam([*self.qf1.parameters(), *self.qf2.parameters()], c.q_lr)
        self.actor_optimizer = adam(list(self.actor.parameters()), c.policy_lr)
        self.target_entropy = (
            c.target_entropy if c.target_entropy is not None else -float(self.act_size)
        )
        self.log_alpha = torch.tensor(
            float(torch.tensor(c.alpha).log()), device=self.device, requires_grad=c.autotune
        )
        self.alpha_optimizer = adam([self.log_alpha], c.alpha_lr or c.q_lr)
        self.build_replay()

    def modules(self) -> dict[str, nn.Module]:
        if self.config.value_network:
            return {
                "actor": self.actor,
                "qf1": self.qf1,
                "qf2": self.qf2,
                "vf": self.vf,
                "vf_target": self.vf_target,
            }
        return {
            "actor": self.actor,
            "qf1": self.qf1,
            "qf2": self.qf2,
            "qf1_target": self.qf1_target,
            "qf2_target": self.qf2_target,
        }

    def target_pairs(self) -> list[tuple[str, str]]:
        """(target, online) module names."""
        if self.config.value_network:
            return [("vf_target", "vf")]
        return [("qf1_target", "qf1"), ("qf2_target", "qf2")]

    def load_payload(self, payload: dict[str, Any]) -> None:
        """As the base; a target net the checkpoint lacks (one of the other SAC variant)
        starts as a copy of its loaded online net."""
        super().load_payload(payload)
        saved, modules = payload["modules"], self.modules()
        for target, online in self.target_pairs():
            if target not in saved and online in saved:
                modules[target].load_state_dict(modules[online].state_dict())

    def actor_spec(self) -> dict[str, Any]:
        a = self.config.actor
        return {
            "type": "squashed_gaussian",
            "obs_size": self.obs_size,
            "act_size": self.act_size,
            "hidden": list(a.hidden),
            "activation": a.activation,
        }

    def explore(self, obs: torch.Tensor) -> torch.Tensor:
        return self.actor.sample(obs, self.gens.actions)[0]

    def update(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        if self.config.value_network:
            return self.update_v1(batch)
        c = self.config
        alpha = self.log_alpha.detach().exp()
        with torch.no_grad():
            next_action, next_logp = self.actor.sample(batch["next_obs"], self.gens.actions)
            q_next = torch.minimum(
                self.qf1_target(batch["next_obs"], next_action),
                self.qf2_target(batch["next_obs"], next_action),
            )
            target = c.reward_scale * batch["rewards"] + c.gamma * (1.0 - batch["terminated"]) * (
                q_next - alpha * next_logp
            )
        metrics = self._critic_step(batch, target)
        self._actor_steps(batch, metrics)
        if self.updates % c.target_network_frequency == 0:
            polyak_update(self.qf1_target, self.qf1, c.tau)
            polyak_update(self.qf2_target, self.qf2, c.tau)
        return metrics

    def _critic_step(
        self, batch: dict[str, torch.Tensor], target: torch.Tensor
    ) -> dict[str, torch.Tensor]:
        """One step of both Q critics towards ``target``; their loss and mean value."""
        q1 = self.qf1(batch["obs"], batch["actions"])
        q2 = self.qf2(batch["obs"], batch["actions"])
        qf_loss = F.mse_loss(q1, target) + F.mse_loss(q2, target)
        self.q_optimizer.zero_grad()
        qf_loss.backward()
        self.q_optimizer.step()
        return {"losses/value_loss": qf_loss.detach() / 2, "losses/qf_values": q1.mean().detach()}

    def _actor_steps(
        self, batch: dict[str, torch.Tensor], metrics: dict[str, torch.Tensor]
    ) -> None:
        """The delayed actor steps, every ``policy_frequency`` updates (their metrics added)."""
        c = self.config
        if self.updates % c.policy_frequency == 0:
            for _ in range(c.policy_frequency):  # compensate for the delay (CleanRL)
                metrics.update(self.update_actor(batch["obs"]))

    @torch.no_grad()
    def v1_targets(self, batch: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """SAC v1's (V target, Q target), both (B,): ``min_i Q_i(s, a) - α log π(a|s)`` with a
        fresh ``a ~ π(·|s)`` (drawn from the action generator), and
        ``s r + γ (1 - terminated) V'(s')``."""
        c = self.config
        alpha = self.log_alpha.detach().exp()
        action, logp = self.actor.sample(batch["obs"], self.gens.actions)
        q = torch.minimum(self.qf1(batch["obs"], action), self.qf2(batch["obs"], action))
        v_target = q - alpha * logp
        q_target = c.reward_scale * batch["rewards"] + c.gamma * (
            1.0 - batch["terminated"]
        ) * self.vf_target(batch["next_obs"])
        return v_target, q_target

    def update_v1(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        c = self.config
        v_target, q_target = self.v1_targets(batch)
        v = self.vf(batch["obs"])
        vf_loss = F.mse_loss(v, v_target)
        self.vf_optimizer.zero_grad()
        vf_loss.backward()
        self.vf_optimizer.step()
        metrics = self._critic_step(batch, q_target)
        metrics["losses/vf_loss"] = vf_loss.detach()
        metrics["losses/vf_values"] = v.mean().detach()
        self._actor_steps(batch, metrics)
        if self.updates % c.target_network_frequency == 0:
            polyak_update(self.vf_target, self.vf, c.tau)
        return metrics

    def update_actor(self, obs: torch.Tensor) -> dict[str, torch.Tensor]:
        alpha = self.log_alpha.detach().exp()
        action, logp = self.actor.sample(obs, self.gens.actions)
        with frozen(self.qf1, self.qf2):
            q = torch.minimum(self.qf1(obs, action), self.qf2(obs, action))
        actor_loss = (alpha * logp - q).mean()
        self.actor_optimizer.zero_grad()
        actor_loss.backward()
        self.actor_optimizer.step()
        metrics = {
            "losses/policy_loss": actor_loss.detach(),
            "losses/entropy": -logp.mean().detach(),
            "losses/alpha": alpha,
        }
        if self.config.autotune:
            alpha_loss = (-self.log_alpha.exp() * (logp.detach() + self.target_entropy)).mean()
            self.alpha_optimizer.zero_grad()
            alpha_loss.backward()
            self.alpha_optimizer.step()
            metrics["losses/alpha_loss"] = alpha_loss.detach()
        return metrics
