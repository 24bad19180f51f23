"""Sampling diversity k (Song et al. 2023, Definitions 1-3) on numpy arrays, torch-free.

A sample is *unordinary* when its advantage is negative and its probability ratio
``r = π_θ(a|s) / π_old(a|s)`` lies outside ``(1-ε, 1+ε)`` (the ends count as outside); k is
the share of unordinary samples in a round. Agrees with
:func:`uavspec.algos.common.losses.unordinary_samples` (same comparisons, in the ratio's dtype).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from uavspec.errors import UavspecError
from uavspec.selfplay.config import DiversityEpoch, Side


def unordinary_mask(
    ratio: np.ndarray, advantages: np.ndarray, clip_coef: float, side: Side = "both"
) -> np.ndarray:
    """(B,) bool: ``A < 0`` and ``r`` outside ``(1-ε, 1+ε)``; ``side="above"`` counts only
    ``r >= 1+ε``, ``"below"`` only ``r <= 1-ε``. ``ratio`` and ``advantages`` (B,)."""
    ratio, advantages = np.asarray(ratio), np.asarray(advantages)
    if ratio.shape != advantages.shape:
        raise UavspecError(
            f"ratio and advantages must have one shape, but got {ratio.shape} and "
            f"{advantages.shape}"
        )
    if not clip_coef > 0:
        raise UavspecError(f"clip_coef must be > 0, but got clip_coef={clip_coef}")
    above = ratio >= 1.0 + clip_coef
    below = ratio <= 1.0 - clip_coef
    if side == "both":
        outside = above | below
    elif side == "above":
        outside = above
    elif side == "below":
        outside = below
    else:
        raise UavspecError(f"side must be 'both', 'above' or 'below', but got side={side!r}")
    return np.asarray((advantages < 0) & outside)


def sampling_diversity(
    ratio: np.ndarray, advantages: np.ndarray, clip_coef: float, side: Side = "both"
) -> float:
    """k in [0, 1]: the share of :func:`unordinary_mask` samples (0 for an empty batch)."""
    mask = unordinary_mask(ratio, advantages, clip_coef, side)
    return float(mask.mean()) if mask.size else 0.0


def epoch_diversity(
    unordinary: Sequence[int], seen: Sequence[int], epoch: DiversityEpoch = "last"
) -> float:
    """A round's k from per-epoch counts (unordinary samples, samples seen) of its PPO epochs
    run, in order: the last epoch's share, the first's, or the share over all of them (0 where
    nothing was seen)."""
    if len(unordinary) != len(seen):
        raise UavspecError(
            f"unordinary and seen must have one length, but got {len(unordinary)} and {len(seen)}"
        )
    if any(u < 0 or u > s for u, s in zip(unordinary, seen, strict=True)):
        raise UavspecError(
            f"counts must satisfy 0 <= unordinary <= seen, but got unordinary={list(unordinary)}, "
            f"seen={list(seen)}"
        )
    if not seen:
        return 0.0
    if epoch == "last":
        u, s = unordinary[-1], seen[-1]
    elif epoch == "first":
        u, s = unordinary[0], seen[0]
    else:
        u, s = sum(unordinary), sum(seen)
    return u / s if s else 0.0
