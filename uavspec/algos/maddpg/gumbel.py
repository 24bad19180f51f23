"""The straight-through Gumbel-softmax sample of a discrete action (Jang et al. 2017), as the
original MADDPG code samples its discrete actions: the goal head of a tuple action
(:class:`~uavspec.algos.common.nets.MixedActor`) in MADDPG's exploration, target actions and
actor loss."""

from __future__ import annotations

import torch
import torch.nn.functional as F


def gumbel_softmax_st(
    logits: torch.Tensor, temperature: float = 1.0, generator: torch.Generator | None = None
) -> torch.Tensor:
    """One-hot samples (..., K) of ``softmax(logits)``: the forward value is the one-hot of
    ``argmax(logits + g)`` (``g`` Gumbel(0, 1) noise drawn from ``generator``), the gradient is
    that of the relaxed ``softmax((logits + g) / temperature)``."""
    u = torch.rand(logits.shape, generator=generator, device=logits.device, dtype=logits.dtype)
    gumbel = -torch.log(-torch.log(u.clamp(1e-20, 1.0 - 1e-7)))
    soft = F.softmax((logits + gumbel) / temperature, dim=-1)
    hard = F.one_hot(soft.argmax(dim=-1), logits.shape[-1]).to(soft.dtype)
    return hard - soft.detach() + soft


__all__ = ["gumbel_softmax_st"]
