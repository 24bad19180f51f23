"""PPO's update over a round's samples, clip or clip2, with the quantities self-play reads.

Besides CleanRL's losses it returns ``dual_clip_fraction`` (the share of samples whose loss the
clip2 bound sets), ``policy_loss_var`` (the population variance of the minibatch policy losses
over the whole update: the smoothness Song et al. 2023's Fig. 4 compares) and ``diversity``,
the round's sampling diversity k (their Definitions 2-3): the share of unordinary samples
(A < 0 and r outside (1-ε, 1+ε), or one side of it) over the minibatches of the chosen epoch(s).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import torch
from torch import nn

from uavspec.algos.common.entity_nets import EntityActorCritic, FleetBatch, LSTMState, fleet_batch
from uavspec.algos.common.losses import (
    dual_clip_active,
    ppo_policy_loss,
    ppo_value_loss,
    unordinary_samples,
)
from uavspec.fleet.types import FleetObservation
from uavspec.selfplay.ppo_config import FleetPPO
from uavspec.selfplay.rollout import Samples

RatioSide = Literal["both", "above", "below"]
DiversityEpoch = Literal["last", "all", "first"]


def _index(samples: Samples, rows: torch.Tensor) -> tuple[FleetBatch, LSTMState | None]:
    picked = rows.numpy()
    obs = FleetObservation(*(field[picked] for field in samples.obs))
    hidden = None if samples.hidden is None else (samples.hidden[0][rows], samples.hidden[1][rows])
    return fleet_batch(obs, torch.device("cpu")), hidden


def ppo_update(
    net: EntityActorCritic,
    optimiser: torch.optim.Optimizer,
    samples: Samples,
    config: FleetPPO,
    *,
    generator: torch.Generator,
    diversity_side: RatioSide = "both",
    diversity_epoch: DiversityEpoch = "last",
) -> dict[str, float]:
    """``update_epochs`` passes of minibatch PPO over ``samples``; the update's metrics."""
    size = len(samples)
    minibatch = max(1, size // config.num_minibatches)
    actions = torch.from_numpy(samples.actions)
    old_log_prob = torch.from_numpy(samples.log_prob).float()
    old_value = torch.from_numpy(samples.value).float()
    advantages_all = torch.from_numpy(samples.advantages).float()
    returns = torch.from_numpy(samples.returns).float()
    policy_losses: list[float] = []
    sums = {
        "value_loss": 0.0,
        "entropy": 0.0,
        "approx_kl": 0.0,
        "clip_fraction": 0.0,
        "dual_clip_fraction": 0.0,
    }
    minibatches = 0
    unordinary_count, diversity_count = 0, 0
    for epoch in range(config.update_epochs):
        order = torch.randperm(size, generator=generator)
        counts_k = (
            diversity_epoch == "all"
            or (diversity_epoch == "last" and epoch == config.update_epochs - 1)
            or (diversity_epoch == "first" and epoch == 0)
        )
        for start in range(0, size - minibatch + 1, minibatch):
            rows = order[start : start + minibatch]
            batch, hidden = _index(samples, rows)
            log_prob, entropy, value, _ = net.evaluate(batch, actions[rows], hidden)
            ratio = torch.exp(log_prob - old_log_prob[rows])
            adv = advantages_all[rows]
            if config.norm_adv and len(rows) > 1:
                adv = (adv - adv.mean()) / (adv.std() + 1e-8)
            policy_loss = ppo_policy_loss(ratio, adv, config.clip_coef, config.dual_clip).mean()
            value_loss = ppo_value_loss(
                value,
                old_value[rows],
                returns[rows],
                config.clip_coef if config.clip_vloss else None,
            )
            entropy_mean = entropy.mean()
            loss = policy_loss + config.vf_coef * value_loss - config.ent_coef * entropy_mean
            optimiser.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(net.parameters(), config.max_grad_norm)
            optimiser.step()
            with torch.no_grad():
                log_ratio = log_prob - old_log_prob[rows]
                sums["approx_kl"] += float(((ratio - 1) - log_ratio).mean())
                sums["clip_fraction"] += float(
                    ((ratio - 1).abs() > config.clip_coef).float().mean()
                )
                sums["dual_clip_fraction"] += float(
                    dual_clip_active(ratio, adv, config.dual_clip).float().mean()
                )
                sums["value_loss"] += float(value_loss)
                sums["entropy"] += float(entropy_mean)
                policy_losses.append(float(policy_loss))
                if counts_k:
                    unordinary_count += int(
                        unordinary_samples(ratio, adv, config.clip_coef, diversity_side).sum()
                    )
                    diversity_count += len(rows)
            minibatches += 1
    metrics = {f"losses/{name}": value / max(minibatches, 1) for name, value in sums.items()}
    metrics["losses/policy_loss"] = float(np.mean(policy_losses))
    metrics["losses/policy_loss_var"] = float(np.var(policy_losses))
    metrics["losses/unordinary_fraction"] = unordinary_count / max(diversity_count, 1)
    return metrics
