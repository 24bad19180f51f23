"""The two-level bootstrap resamples seeds, then episodes: its intervals carry the spread
between seeds that pooling every episode would hide."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.study.bootstrap import difference_interval, mean_interval, two_level_means


def test_constant_groups_give_a_point_interval() -> None:
    assert mean_interval([[3.0] * 10, [3.0] * 7]) == (3.0, 3.0, 3.0)


def test_seeds_that_disagree_widen_the_interval_beyond_the_pooled_one() -> None:
    rng = np.random.default_rng(0)
    groups = [rng.normal(mu, 1.0, 500) for mu in (0.0, 10.0, 20.0)]
    mean, low, high = mean_interval(groups)
    assert mean == pytest.approx(np.mean(np.concatenate(groups)))
    pooled_half_width = 1.96 * np.concatenate(groups).std() / np.sqrt(1500)
    assert high - low > 10 * 2 * pooled_half_width
    # a replicate is a mean over three drawn seeds: never beyond the extreme seeds
    replicates = two_level_means(groups)
    assert replicates.min() >= -1.0 and replicates.max() <= 21.0


def test_one_seed_resamples_its_episodes() -> None:
    values = np.arange(100.0)
    _, low, high = mean_interval([values])
    half = 1.96 * values.std() / 10
    assert (high - low) / 2 == pytest.approx(half, rel=0.15)


def test_the_difference_of_a_set_with_itself_straddles_zero() -> None:
    rng = np.random.default_rng(1)
    groups = [rng.normal(0.0, 1.0, 200) for _ in range(5)]
    diff, low, high = difference_interval(groups, groups)
    assert diff == 0.0 and low < 0.0 < high
    shifted = [g + 5.0 for g in groups]
    diff, low, high = difference_interval(shifted, groups)
    assert diff == pytest.approx(5.0) and low > 4.0


def test_an_empty_group_is_refused() -> None:
    with pytest.raises(ValueError, match="at least one value"):
        two_level_means([[1.0], []])
