"""Layout-aware success-rate intervals: percentile bootstraps over clusters of episodes.

Episodes that share a tree layout (and its start draws) are not independent: a pooled
binomial (Wilson) interval over them is too narrow when layouts differ in difficulty. The
cluster is the unit that is resampled:

- :func:`layout_interval`: one policy on one scenario; the layouts are resampled with
  replacement and the success rate of the resampled episodes (successes over episodes of the
  drawn layouts) is computed per resample;
- :func:`seed_layout_interval`: several training seeds; the seeds are resampled, then the
  layouts within each drawn seed, and the rate of all resampled episodes is computed;
- :func:`mean_interval` / :func:`difference_interval`: the same two levels for a continuous
  value per episode (a return): the seeds resampled, then each drawn seed's episodes, and the
  mean over seeds of each seed's mean computed per resample (:func:`two_level_means`).

The interval is the 2.5 % and 97.5 % quantiles of :data:`RESAMPLES` resamples drawn from
``numpy.random.default_rng(BOOTSTRAP_SEED)`` (the same numbers for the same input, always).
Fewer than two clusters give ``None``: one layout (or one seed) says nothing about the spread
between them. Pure functions of their arguments; no global RNG.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

RESAMPLES = 10_000
"""Bootstrap resamples of every interval."""

BOOTSTRAP_SEED = 0
"""Seed of the bootstrap's generator (fixed: an interval is a function of its data)."""

LEVEL = 0.95
"""Coverage of the percentile intervals."""

LAYOUT_METHOD = "layout_bootstrap"
"""The name of :func:`layout_interval` in results and reports."""

SEED_LAYOUT_METHOD = "seed_layout_bootstrap"
"""The name of :func:`seed_layout_interval` in results and reports."""

ONE_LAYOUT_METHOD = "wilson_one_layout"
"""A Wilson interval over the episodes of one fixed layout (a scenario's own ``layout_seed``)."""

METHOD_TEXT = {
    LAYOUT_METHOD: f"percentile bootstrap over layouts ({RESAMPLES:,} resamples, seed "
    f"{BOOTSTRAP_SEED})",
    SEED_LAYOUT_METHOD: f"two-level percentile bootstrap, seeds then layouts within each seed "
    f"({RESAMPLES:,} resamples, seed {BOOTSTRAP_SEED})",
    "wilson": "Wilson score interval (independent episodes, a new layout each)",
    ONE_LAYOUT_METHOD: "Wilson score interval over the starts of one fixed layout (says "
    "nothing about other layouts)",
    "student_t": "Student-t interval over the seeds' success rates",
}
"""One line per interval method, for reports."""


def _check(successes: Sequence[int], episodes: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    s = np.asarray(successes, dtype=np.int64)
    n = np.asarray(episodes, dtype=np.int64)
    if s.shape != n.shape or s.ndim != 1:
        raise ValueError(
            f"successes and episodes must be equal-length lists, but got {s.shape} and {n.shape}"
        )
    if np.any(n < 1) or np.any(s < 0) or np.any(s > n):
        raise ValueError("every layout needs episodes >= 1 and 0 <= successes <= episodes")
    return s, n


def _quantiles(rates: np.ndarray, level: float) -> tuple[float, float]:
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(rates, [tail, 1.0 - tail])
    return (float(low), float(high))


def layout_interval(
    successes: Sequence[int],
    episodes: Sequence[int],
    *,
    resamples: int = RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
    level: float = LEVEL,
) -> tuple[float, float] | None:
    """Cluster bootstrap interval of the success rate: ``successes[l]`` of ``episodes[l]``
    per layout ``l``; None for fewer than two layouts.

    >>> layout_interval([5, 5, 5], [10, 10, 10])
    (0.5, 0.5)
    """
    s, n = _check(successes, episodes)
    if len(s) < 2:
        return None
    rng = np.random.default_rng(seed)
    drawn = rng.integers(0, len(s), size=(resamples, len(s)))
    rates = s[drawn].sum(axis=1) / n[drawn].sum(axis=1)
    return _quantiles(rates, level)


def seed_layout_interval(
    per_seed: Sequence[tuple[Sequence[int], Sequence[int]]],
    *,
    resamples: int = RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
    level: float = LEVEL,
) -> tuple[float, float] | None:
    """Two-level bootstrap interval: ``per_seed[k] = (successes, episodes)`` per layout of
    training seed ``k``. Each resample draws as many seeds as there are, with replacement, and
    within each drawn seed as many of its layouts as it has; the rate is the successes over the
    episodes of everything drawn. None for fewer than two seeds."""
    if len(per_seed) < 2:
        return None
    checked = [_check(s, n) for s, n in per_seed]
    counts = np.array([len(s) for s, _ in checked])
    width = int(counts.max())
    succ = np.zeros((len(checked), width), dtype=np.int64)
    eps = np.zeros((len(checked), width), dtype=np.int64)
    for k, (s, n) in enumerate(checked):
        succ[k, : len(s)], eps[k, : len(n)] = s, n
    rng = np.random.default_rng(seed)
    seeds = rng.integers(0, len(checked), size=(resamples, len(checked)))
    within = counts[seeds]  # (B, S): layouts of each drawn seed
    draws = np.floor(rng.random((resamples, len(checked), width)) * within[..., None])
    layouts = draws.astype(np.int64)
    used = np.arange(width)[None, None, :] < within[..., None]
    rows = seeds[..., None]
    total_s = np.where(used, succ[rows, layouts], 0).sum(axis=(1, 2))
    total_n = np.where(used, eps[rows, layouts], 0).sum(axis=(1, 2))
    return _quantiles(total_s / total_n, level)


def two_level_means(
    groups: Sequence[Sequence[float]], *, resamples: int = RESAMPLES, seed: int = BOOTSTRAP_SEED
) -> np.ndarray:
    """(resamples,) bootstrap replicates of the mean over groups of each group's mean: each
    replicate resamples the groups (seeds) with replacement, then the values (episodes) of
    every drawn group with replacement. One group: its episodes alone are resampled."""
    arrays = [np.asarray(g, dtype=np.float64) for g in groups]
    if not arrays or any(a.size == 0 for a in arrays):
        raise ValueError("every group needs at least one value")
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(arrays), size=(resamples, len(arrays)))
    group_means = np.empty((resamples, len(arrays)))
    for k, array in enumerate(arrays):
        # the replicates that draw group k, each resampling its values
        rows, cols = np.nonzero(picks == k)
        resampled = array[rng.integers(0, array.size, size=(rows.size, array.size))]
        group_means[rows, cols] = resampled.mean(axis=1)
    return np.asarray(group_means.mean(axis=1))


def mean_interval(
    groups: Sequence[Sequence[float]],
    *,
    level: float = LEVEL,
    resamples: int = RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> tuple[float, float, float]:
    """(mean over groups of the group means, low, high): the percentile interval of
    :func:`two_level_means` at ``level``."""
    mean = float(np.mean([np.mean(g) for g in groups]))
    replicates = two_level_means(groups, resamples=resamples, seed=seed)
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(replicates, [tail, 100.0 - tail])
    return mean, float(low), float(high)


def difference_interval(
    first: Sequence[Sequence[float]],
    second: Sequence[Sequence[float]],
    *,
    level: float = LEVEL,
    resamples: int = RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> tuple[float, float, float]:
    """(mean(first) - mean(second), low, high) of two independently trained sets of groups,
    each resampled on its own (seeds, then episodes)."""
    a = two_level_means(first, resamples=resamples, seed=seed)
    b = two_level_means(second, resamples=resamples, seed=seed + 1)
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(a - b, [tail, 100.0 - tail])
    diff = float(np.mean([np.mean(g) for g in first]) - np.mean([np.mean(g) for g in second]))
    return diff, float(low), float(high)


__all__ = [
    "BOOTSTRAP_SEED",
    "LAYOUT_METHOD",
    "LEVEL",
    "METHOD_TEXT",
    "ONE_LAYOUT_METHOD",
    "RESAMPLES",
    "SEED_LAYOUT_METHOD",
    "difference_interval",
    "layout_interval",
    "mean_interval",
    "seed_layout_interval",
    "two_level_means",
]
