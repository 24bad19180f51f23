"""Returns and advantages as pure functions of (T, N) arrays: T steps of N envs.

Step ``t`` is the transition ``s_t, a_t -> r_t, s_{t+1}``. ``terminated[t]`` means ``s_{t+1}``
is terminal (its value is 0); ``dones[t] = terminated | truncated`` ends the episode, so no
credit flows from step ``t+1`` (the next episode) back to ``t``.
"""

from __future__ import annotations

import numpy as np


def discounted_returns(rewards: np.ndarray, dones: np.ndarray, gamma: float) -> np.ndarray:
    """Monte-Carlo returns ``G_t = r_t + γ (1 - done_t) G_{t+1}``, with ``G_T = 0``.

    rewards, dones: (T, N). Returns (T, N) float, each episode's return-to-go.
    """
    returns = np.zeros(rewards.shape, dtype=np.float64)
    future = np.zeros(rewards.shape[1:], dtype=np.float64)
    for t in range(rewards.shape[0] - 1, -1, -1):
        future = rewards[t] + gamma * (1.0 - dones[t]) * future
        returns[t] = future
    return returns


def next_values(
    values: np.ndarray, last_values: np.ndarray, final_values: np.ndarray, dones: np.ndarray
) -> np.ndarray:
    """``V(s_{t+1})`` per step: ``values[t+1]`` (``last_values`` after the last step), or on a
    done step the value of the true last observation, ``final_values[t] = V(final_obs_t)``.

    values, final_values, dones: (T, N); last_values: (N,). Returns (T, N).
    """
    following = np.concatenate([values[1:], last_values[None]], axis=0)
    return np.where(dones, final_values, following)


def gae(
    rewards: np.ndarray,
    values: np.ndarray,
    next_values: np.ndarray,
    terminated: np.ndarray,
    dones: np.ndarray,
    gamma: float,
    lam: float,
) -> np.ndarray:
    """Generalised advantage estimation (Schulman et al. 2016).

    ``δ_t = r_t + γ (1 - terminated_t) V(s_{t+1}) - V(s_t)``,
    ``A_t = δ_t + γ λ (1 - done_t) A_{t+1}``, ``A_T = 0``. A truncated step bootstraps from
    ``V(s_{t+1})`` (the final observation's value) but passes no credit across the reset.
    All inputs (T, N); returns the advantages (T, N) in float64.
    """
    delta = rewards + gamma * (1.0 - terminated) * next_values - values
    advantages = np.zeros(rewards.shape, dtype=np.float64)
    running = np.zeros(rewards.shape[1:], dtype=np.float64)
    for t in range(rewards.shape[0] - 1, -1, -1):
        running = delta[t] + gamma * lam * (1.0 - dones[t]) * running
        advantages[t] = running
    return advantages


def explained_variance(predicted: np.ndarray, target: np.ndarray) -> float:
    """``1 - Var(target - predicted) / Var(target)``; NaN when the target is constant."""
    var = float(np.var(target))
    return float("nan") if var == 0.0 else 1.0 - float(np.var(target - predicted)) / var
