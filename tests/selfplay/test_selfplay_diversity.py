"""Sampling diversity k (Song et al. 2023, Definitions 2-3) by hand, per side, and agreement with
the torch version in uavspec.algos.common.losses."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.errors import UavspecError
from uavspec.selfplay import epoch_diversity, sampling_diversity, unordinary_mask
from uavspec.selfplay.config import Side

RATIO = np.array([0.5, 1.0, 1.5, 3.0, 0.5, 3.0, 1.1, 5.0, 0.8, 1.2])
ADV = np.array([1.0, 1.0, 1.0, -1.0, -1.0, 2.0, -2.0, -0.5, -1.0, -1.0])
# A < 0 at 3 (r 3), 4 (r .5), 6 (r 1.1: inside), 7 (r 5), 8 (r .8: an end), 9 (r 1.2: an end)


@pytest.mark.parametrize(
    ("side", "expected"),
    [("both", [3, 4, 7, 8, 9]), ("above", [3, 7, 9]), ("below", [4, 8])],
)
def test_unordinary_by_hand(side: Side, expected: list[int]) -> None:
    mask = unordinary_mask(RATIO, ADV, 0.2, side)
    assert np.flatnonzero(mask).tolist() == expected
    assert sampling_diversity(RATIO, ADV, 0.2, side) == len(expected) / 10


def test_k_edges_and_errors() -> None:
    assert sampling_diversity(np.zeros(0), np.zeros(0), 0.2) == 0.0
    # positive advantages never count, however far the ratio
    assert sampling_diversity(np.array([0.0, 9.0]), np.array([1.0, 0.0]), 0.2) == 0.0
    with pytest.raises(UavspecError, match="one shape"):
        sampling_diversity(np.ones(3), np.ones(2), 0.2)
    with pytest.raises(UavspecError, match="clip_coef must be > 0"):
        sampling_diversity(np.ones(3), np.ones(3), 0.0)
    with pytest.raises(UavspecError, match="side must be"):
        sampling_diversity(np.ones(3), np.ones(3), 0.2, "outside")  # type: ignore[arg-type]


def test_epoch_diversity_picks_the_epochs() -> None:
    unordinary, seen = [0, 3, 6], [10, 10, 20]
    assert epoch_diversity(unordinary, seen, "last") == 6 / 20
    assert epoch_diversity(unordinary, seen, "first") == 0.0
    assert epoch_diversity(unordinary, seen, "all") == 9 / 40
    assert epoch_diversity([], [], "last") == 0.0
    with pytest.raises(UavspecError, match="0 <= unordinary <= seen"):
        epoch_diversity([11], [10])


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("side", ["both", "above", "below"])
def test_agrees_with_torch(dtype: type, side: Side) -> None:
    torch = pytest.importorskip("torch")
    from uavspec.algos.common.losses import unordinary_samples

    rng = np.random.default_rng(3)
    ratio: np.ndarray = np.concatenate([rng.uniform(0.5, 1.5, 500), [0.8, 1.2, 0.7, 1.3]]).astype(
        dtype
    )
    adv: np.ndarray = np.concatenate([rng.normal(size=500), -np.ones(4)]).astype(dtype)
    for eps in (0.2, 0.3):
        ours = unordinary_mask(ratio, adv, eps, side)
        theirs = unordinary_samples(torch.from_numpy(ratio), torch.from_numpy(adv), eps, side)
        assert np.array_equal(ours, theirs.numpy())
        assert 0 < ours.sum() < ours.size
    # the default is the paper's two-sided count
    default = unordinary_samples(torch.from_numpy(ratio), torch.from_numpy(adv), 0.2)
    assert np.array_equal(default.numpy(), unordinary_mask(ratio, adv, 0.2))
