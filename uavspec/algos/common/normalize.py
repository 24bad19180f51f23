"""Running statistics for observation and reward normalisation (numpy, float64)."""

from __future__ import annotations

import numpy as np


class RunningMeanStd:
    """Mean and variance of every sample seen, merged batch by batch (Chan et al. 1979)."""

    def __init__(self, shape: tuple[int, ...] = (), epsilon: float = 1e-4) -> None:
        self.mean = np.zeros(shape, dtype=np.float64)
        self.var = np.ones(shape, dtype=np.float64)
        self.count = epsilon  # as gymnasium: a tiny prior at mean 0, var 1

    def update(self, batch: np.ndarray) -> None:
        """Merge a batch (B, *shape)."""
        b_count = batch.shape[0]
        if batch.ndim > 1:  # batch.mean(axis=0) and .var(axis=0), the sum taken once
            b_mean = np.add.reduce(batch, axis=0) / b_count
            centred = batch - b_mean
            b_var = np.add.reduce(centred * centred, axis=0) / b_count
        elif batch.dtype == np.float64:  # what .mean() and .var() compute, without their
            b_mean = np.add.reduce(batch) / b_count  # Python-level wrappers (float64 only)
            centred = batch - b_mean
            b_var = np.add.reduce(centred * centred) / b_count
        else:  # numpy's scalar means differ in the last bit for float32
            b_mean, b_var = batch.mean(axis=0), batch.var(axis=0)
        delta = b_mean - self.mean
        total = self.count + b_count
        m2 = self.var * self.count + b_var * b_count + delta**2 * self.count * b_count / total
        self.mean = self.mean + delta * b_count / total
        self.var = m2 / total
        self.count = total

    def carry(self, max_count: float, var_floor: float) -> None:
        """Keep the mean, raise the variance to ``var_floor`` and cap the count at ``max_count``.

        For statistics carried into a new task: with ``count = min(count, max_count)`` the
        next ``max_count`` samples weigh as much as everything seen before, so a channel that
        never varied (``var ≈ 0``) adapts within a few thousand samples instead of saturating
        at the clip; the floor bounds ``|x - mean| / sqrt(var)`` in the meantime.
        """
        self.var = np.maximum(self.var, var_floor)
        self.count = min(self.count, float(max_count))

    def state_dict(self) -> dict[str, object]:
        return {"mean": self.mean.tolist(), "var": self.var.tolist(), "count": float(self.count)}

    def load_state_dict(self, state: dict[str, object]) -> None:
        self.mean = np.asarray(state["mean"], dtype=np.float64)
        self.var = np.asarray(state["var"], dtype=np.float64)
        self.count = float(state["count"])  # type: ignore[arg-type]


class ObsNormalizer:
    """``clip((x - mean) / sqrt(var + 1e-8), ±clip)`` with statistics of all observations seen."""

    def __init__(self, size: int, clip: float) -> None:
        self.rms = RunningMeanStd((size,))
        self.clip = clip

    def __call__(self, obs: np.ndarray, update: bool) -> np.ndarray:
        """Normalise obs (B, D) as float32; ``update`` first merges the batch into the stats."""
        if update:
            self.rms.update(obs)
        z = (obs - self.rms.mean) / np.sqrt(self.rms.var + 1e-8)
        return np.clip(z, -self.clip, self.clip).astype(np.float32)

    def state_dict(self) -> dict[str, object]:
        return {**self.rms.state_dict(), "clip": self.clip}

    def load_state_dict(self, state: dict[str, object]) -> None:
        self.rms.load_state_dict(state)
        self.clip = float(state["clip"])  # type: ignore[arg-type]


class RewardNormalizer:
    """Scale rewards by the running std of the discounted return (as gymnasium's
    ``NormalizeReward``): ``R ← γ R + r``, ``r' = clip(r / sqrt(Var(R) + 1e-8), ±clip)``,
    ``R ← 0`` where the episode ended."""

    def __init__(self, num_envs: int, gamma: float, clip: float) -> None:
        self.rms = RunningMeanStd(())
        self.discounted = np.zeros(num_envs, dtype=np.float64)
        self.gamma = gamma
        self.clip = clip

    def __call__(self, rewards: np.ndarray, dones: np.ndarray) -> np.ndarray:
        """rewards, dones: (N,). Returns the scaled rewards (N,) float64."""
        self.discounted = self.gamma * self.discounted + rewards
        self.rms.update(self.discounted)
        scaled = np.clip(rewards / np.sqrt(self.rms.var + 1e-8), -self.clip, self.clip)
        self.discounted = np.where(dones, 0.0, self.discounted)
        return scaled
