"""PPO's clipped, dual-clipped and value losses against hand-computed values."""

from __future__ import annotations

import torch

from uavspec.algos.common.losses import ppo_policy_loss, ppo_value_loss

RATIO = torch.tensor([0.5, 1.0, 1.5, 3.0, 0.5, 3.0, 1.1, 5.0])
ADV = torch.tensor([1.0, 1.0, 1.0, -1.0, -1.0, 2.0, -2.0, -0.5])


def test_clipped_surrogate_by_hand() -> None:
    # max(-A r, -A clip(r, 0.8, 1.2)) per sample
    expected = torch.tensor([-0.5, -1.0, -1.2, 3.0, 0.8, -2.4, 2.2, 2.5])
    loss = ppo_policy_loss(RATIO, ADV, clip_coef=0.2, dual_clip=None)
    torch.testing.assert_close(loss, expected, rtol=0, atol=1e-6)


def test_dual_clip_bounds_the_loss_of_negative_advantages_only() -> None:
    # τ = 2: for A < 0 the loss is min(clipped loss, -2 A): 3.0 -> 2.0 and 2.5 -> 1.0
    expected = torch.tensor([-0.5, -1.0, -1.2, 2.0, 0.8, -2.4, 2.2, 1.0])
    loss = ppo_policy_loss(RATIO, ADV, clip_coef=0.2, dual_clip=2.0)
    torch.testing.assert_close(loss, expected, rtol=0, atol=1e-6)


def test_dual_clip_gradient_vanishes_beyond_tau() -> None:
    ratio = torch.tensor([3.0, 1.5], requires_grad=True)
    ppo_policy_loss(ratio, torch.tensor([-1.0, -1.0]), 0.2, 2.0).sum().backward()
    assert ratio.grad is not None
    torch.testing.assert_close(ratio.grad, torch.tensor([0.0, 1.0]))


def test_value_loss_clipped_and_unclipped_by_hand() -> None:
    values, old, returns = (
        torch.tensor([1.0, 2.5]),
        torch.tensor([0.0, 2.0]),
        torch.tensor([0.5, 3.0]),
    )
    # unclipped: (0.5², 0.5²) -> 0.125; clipped updates 0.2 and 2.2: max(.25, .09), max(.25, .64)
    torch.testing.assert_close(ppo_value_loss(values, old, returns, None), torch.tensor(0.125))
    torch.testing.assert_close(ppo_value_loss(values, old, returns, 0.2), torch.tensor(0.2225))
