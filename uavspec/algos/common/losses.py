"""Policy-gradient losses as pure torch functions (to minimise)."""

from __future__ import annotations

from typing import Literal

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


def dual_clip_active(
    ratio: torch.Tensor, advantages: torch.Tensor, dual_clip: float | None
) -> torch.Tensor:
    """(B,) bool: where the dual-clip bound ``-τ A`` sets :func:`ppo_policy_loss`, i.e.
    ``A < 0`` and ``r > τ`` (``max(r, clip(r)) > τ`` reduces to ``r > τ`` for ``τ > 1``);
    all False when ``dual_clip`` is None."""
    if dual_clip is None:
        return torch.zeros_like(ratio, dtype=torch.bool)
    return (advantages < 0) & (ratio > dual_clip)


def unordinary_samples(
    ratio: torch.Tensor,
    advantages: torch.Tensor,
    clip_coef: float,
    side: Literal["both", "above", "below"] = "both",
) -> torch.Tensor:
    """(B,) bool: Song et al. (2023)'s *unordinary* samples (their Definition 2): ``A < 0``
    and ``r ∉ (1-ε, 1+ε)``. Their share in a round is the round's sampling diversity k
    (Definition 3). ``side="above"`` counts only ``r >= 1+ε``, ``"below"`` only ``r <= 1-ε``
    (as :func:`uavspec.selfplay.diversity.unordinary_mask`)."""
    above = ratio >= 1.0 + clip_coef
    below = ratio <= 1.0 - clip_coef
    if side == "both":
        outside = above | below
    elif side == "above":
        outside = above
    elif side == "below":
        outside = below
    else:
        raise ValueError(f"side must be 'both', 'above' or 'below', but got side={side!r}")
    return (advantages < 0) & outside
