"""Gradient statistics of a Monte-Carlo policy gradient, as pure torch functions.

The batch gradient is the mean of ``N`` per-episode estimates ``h_i`` (``ḡ = (1/N) Σ h_i``);
how noisy it is shows in the variance of that mean, ``tr Cov(h) / N``, and in its
signal-to-noise ratio ``‖ḡ‖² / (tr Cov(h) / N)`` (below 1: the noise outweighs the direction).
"""

from __future__ import annotations

from collections.abc import Sequence

import torch


def per_group_gradients(
    loss_terms: torch.Tensor,
    groups: torch.Tensor,
    num_groups: int,
    params: Sequence[torch.Tensor],
) -> torch.Tensor:
    """Flat gradients (G, P) of ``Σ_{rows in group g} loss_terms`` for each group ``g``.

    ``loss_terms`` (B,) is one loss contribution per row (still in the autograd graph, which
    is kept for a later backward); ``groups`` (B,) the group index of each row in [0, G).
    """
    rows = []
    for g in range(num_groups):
        grads = torch.autograd.grad(
            loss_terms[groups == g].sum(), params, retain_graph=True, allow_unused=True
        )
        flat = [
            torch.zeros_like(p).reshape(-1) if d is None else d.reshape(-1)
            for p, d in zip(params, grads, strict=True)
        ]
        rows.append(torch.cat(flat))
    return torch.stack(rows)


def mean_gradient_variance(estimates: torch.Tensor) -> tuple[float, float]:
    """(``tr Cov(h) / N``, ``‖ḡ‖² / (tr Cov(h) / N)``) of N >= 2 estimates ``h`` (N, P):
    the variance of their mean (unbiased sample covariance) and the mean's signal-to-noise
    ratio (inf when the estimates are identical)."""
    n = estimates.shape[0]
    if n < 2:
        raise ValueError(f"n must be >= 2 estimates, but got n={n}")
    h = estimates.double()
    mean = h.mean(0)
    variance = float(((h - mean) ** 2).sum() / (n - 1) / n)
    signal = float((mean**2).sum())
    return variance, (signal / variance if variance > 0 else float("inf"))
