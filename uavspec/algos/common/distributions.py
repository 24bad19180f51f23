"""Log-densities of the policies' distributions, as pure torch functions."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F

_LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)


def gaussian_log_prob(x: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor) -> torch.Tensor:
    """``log N(x; μ, diag σ²)`` summed over the last axis: (B, A) -> (B,)."""
    z = (x - mean) * torch.exp(-log_std)
    return (-0.5 * z * z - log_std - _LOG_SQRT_2PI).sum(-1)


def gaussian_entropy(log_std: torch.Tensor) -> torch.Tensor:
    """Entropy of a diagonal Gaussian, ``Σ (log σ + ½ log 2πe)``: (B, A) -> (B,)."""
    return (log_std + 0.5 + _LOG_SQRT_2PI).sum(-1)


def tanh_log_det_jacobian(u: torch.Tensor) -> torch.Tensor:
    """``Σ log(1 - tanh(u)²) = Σ 2 (log 2 - u - softplus(-2u))`` (stable for large |u|)."""
    return (2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))).sum(-1)


def squashed_gaussian_log_prob(
    u: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor
) -> torch.Tensor:
    """Log-density of ``a = tanh(u)``, ``u ~ N(μ, σ²)``, by the change of variables:
    ``log p(a) = log N(u; μ, σ²) - Σ log(1 - tanh(u)²)``. (B, A) -> (B,)."""
    return gaussian_log_prob(u, mean, log_std) - tanh_log_det_jacobian(u)


def squashed_gaussian_sample(
    mean: torch.Tensor, log_std: torch.Tensor, generator: torch.Generator | None
) -> tuple[torch.Tensor, torch.Tensor]:
    """Reparameterised sample ``a = tanh(μ + σ ε)`` and its log-density (B,)."""
    eps = torch.randn(mean.shape, generator=generator, device=mean.device)
    u = mean + log_std.exp() * eps
    return torch.tanh(u), squashed_gaussian_log_prob(u, mean, log_std)
