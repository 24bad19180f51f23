"""The tanh-squashed Gaussian's log-density against the change of variables, numerically."""

from __future__ import annotations

import math

import numpy as np
import torch

from uavspec.algos.common.distributions import (
    gaussian_entropy,
    gaussian_log_prob,
    squashed_gaussian_log_prob,
    squashed_gaussian_sample,
)

MU, SIGMA = 0.3, 0.8


def _cdf_of_tanh_gaussian(y: np.ndarray) -> np.ndarray:
    """P(tanh(U) <= y) = Φ((atanh(y) - μ)/σ) for U ~ N(μ, σ²)."""
    z = (np.arctanh(y) - MU) / SIGMA
    return 0.5 * (1.0 + np.vectorize(math.erf)(z / math.sqrt(2.0)))


def _density(y: np.ndarray) -> np.ndarray:
    u = torch.atanh(torch.as_tensor(y, dtype=torch.float64))[:, None]
    mean = torch.full_like(u, MU)
    log_std = torch.full_like(u, math.log(SIGMA))
    return squashed_gaussian_log_prob(u, mean, log_std).exp().numpy()


def test_log_prob_is_the_derivative_of_the_cdf() -> None:
    y = np.linspace(-0.99, 0.99, 199)
    h = 1e-6
    numeric = (_cdf_of_tanh_gaussian(y + h) - _cdf_of_tanh_gaussian(y - h)) / (2 * h)
    np.testing.assert_allclose(_density(y), numeric, rtol=1e-5)


def test_density_integrates_to_one() -> None:
    u = np.linspace(-12, 12, 200_001)  # integrate p(y) dy over y = tanh(u), dy = (1 - y²) du
    y = np.tanh(u)
    density = _density(np.clip(y, -1 + 1e-15, 1 - 1e-15))
    integral = np.trapz(density * (1 - y**2), u)
    assert abs(integral - 1.0) < 1e-6


def test_stable_for_saturated_actions() -> None:
    u = torch.tensor([[30.0, -30.0]])
    logp = squashed_gaussian_log_prob(u, torch.zeros_like(u), torch.zeros_like(u))
    assert torch.isfinite(logp).all()


def test_sample_returns_tanh_of_a_gaussian_draw_and_its_log_prob() -> None:
    mean, log_std = torch.tensor([[0.2, -0.4]]), torch.tensor([[-0.5, 0.1]])
    action, logp = squashed_gaussian_sample(mean, log_std, torch.Generator().manual_seed(0))
    eps = torch.randn((1, 2), generator=torch.Generator().manual_seed(0))
    u = mean + log_std.exp() * eps
    torch.testing.assert_close(action, torch.tanh(u))
    torch.testing.assert_close(logp, squashed_gaussian_log_prob(u, mean, log_std))


def test_gaussian_log_prob_and_entropy_match_torch() -> None:
    x, mean, log_std = (
        torch.tensor([[0.5, -1.0]]),
        torch.tensor([[0.1, 0.2]]),
        torch.tensor([[-0.3, 0.4]]),
    )
    normal = torch.distributions.Normal(mean, log_std.exp())
    torch.testing.assert_close(gaussian_log_prob(x, mean, log_std), normal.log_prob(x).sum(-1))
    torch.testing.assert_close(gaussian_entropy(log_std), normal.entropy().sum(-1))
