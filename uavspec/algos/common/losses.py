"""Policy-gradient losses as pure torch functions (to minimise)."""

from __future__ import annotations

import torch


def ppo_policy_loss(
    ratio: torch.Tensor, advantages: torch.Tensor, clip_coef: float, dual_clip: float | None
) -> torch.Tensor:
    """Per-sample clipped surrogate loss (B,).

    ``L = max(-A r, -A clip(r, 1-ε, 1+ε))`` (PPO); with dual-clip τ (Ye et al. 2020), for
    ``A < 0``: ``L = min(L, -τ A)``, so a very large ratio on a bad action adds a bounded loss.
    """
    clipped = torch.clamp(ratio, 1.0 - clip_coef, 1.0 + clip_coef)
    loss = torch.maximum(-advantages * ratio, -advantages * clipped)
    if dual_clip is not None:
        loss = torch.where(advantages < 0, torch.minimum(loss, -dual_clip * advantages), loss)
    return loss


def ppo_value_loss(
    values: torch.Tensor,
    old_values: torch.Tensor,
    returns: torch.Tensor,
    clip_coef: float | None,
) -> torch.Tensor:
    """``½ mean (V - R)²``; with ``clip_coef`` the pessimistic max with the clipped update
    ``V_old + clip(V - V_old, ±ε)`` (CleanRL / OpenAI baselines)."""
    unclipped = (values - returns) ** 2
    if clip_coef is None:
        return 0.5 * unclipped.mean()
    v_clipped = old_values + torch.clamp(values - old_values, -clip_coef, clip_coef)
    return 0.5 * torch.maximum(unclipped, (v_clipped - returns) ** 2).mean()
