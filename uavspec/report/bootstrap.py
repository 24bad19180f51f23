"""Intervals that respect how a study's numbers were drawn: training seeds first, then the
test episodes of each seed (episodes of one trained policy are not independent draws of the
method's performance; seeds are).

Pure numpy, a fixed generator seed: a report renders identically from the same files.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

DRAWS = 2000


def two_level_means(
    groups: Sequence[Sequence[float]], *, draws: int = DRAWS, seed: int = 2020
) -> np.ndarray:
    """(draws,) bootstrap replicates of the mean over groups of each group's mean: each
    replicate resamples the groups (seeds) with replacement, then the values (episodes) of
    every drawn group with replacement. One group: its episodes alone are resampled."""
    arrays = [np.asarray(g, dtype=np.float64) for g in groups]
    if not arrays or any(a.size == 0 for a in arrays):
        raise ValueError("every group needs at least one value")
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(arrays), size=(draws, len(arrays)))
    group_means = np.empty((draws, len(arrays)))
    for k, array in enumerate(arrays):
        # the replicates that draw group k, each resampling its values
        rows, cols = np.nonzero(picks == k)
        resampled = array[rng.integers(0, array.size, size=(rows.size, array.size))]
        group_means[rows, cols] = resampled.mean(axis=1)
    return np.asarray(group_means.mean(axis=1))


def mean_interval(
    groups: Sequence[Sequence[float]], *, level: float = 0.95, seed: int = 2020
) -> tuple[float, float, float]:
    """(mean over groups of the group means, low, high): the percentile interval of
    :func:`two_level_means` at ``level``."""
    mean = float(np.mean([np.mean(g) for g in groups]))
    replicates = two_level_means(groups, seed=seed)
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(replicates, [tail, 100.0 - tail])
    return mean, float(low), float(high)


def difference_interval(
    first: Sequence[Sequence[float]],
    second: Sequence[Sequence[float]],
    *,
    level: float = 0.95,
    seed: int = 2020,
) -> tuple[float, float, float]:
    """(mean(first) - mean(second), low, high) of two independently trained sets of groups,
    each resampled on its own (seeds, then episodes)."""
    a = two_level_means(first, seed=seed)
    b = two_level_means(second, seed=seed + 1)
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(a - b, [tail, 100.0 - tail])
    diff = float(np.mean([np.mean(g) for g in first]) - np.mean([np.mean(g) for g in second]))
    return diff, float(low), float(high)


__all__ = ["DRAWS", "difference_interval", "mean_interval", "two_level_means"]
