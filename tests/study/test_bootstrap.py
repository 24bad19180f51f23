"""Layout-aware success-rate intervals: known answers and properties of the bootstraps."""

from __future__ import annotations

import pytest

from uavspec.study.bootstrap import RESAMPLES, layout_interval, seed_layout_interval
from uavspec.study.evaluate import wilson_interval


def test_layout_interval_collapses_when_every_layout_has_the_same_rate() -> None:
    assert layout_interval([7, 7, 7, 7], [10, 10, 10, 10]) == (0.7, 0.7)
    assert layout_interval([0] * 20, [25] * 20) == (0.0, 0.0)
    assert layout_interval([25] * 20, [25] * 20) == (1.0, 1.0)


def test_layout_interval_widens_with_the_spread_between_layouts() -> None:
    # 20 layouts of 25 episodes and the same pooled rate (0.8): alike, then all-or-nothing.
    alike = layout_interval([20] * 20, [25] * 20)
    mixed = layout_interval([21, 19] * 10, [25] * 20)
    extreme = layout_interval([25] * 16 + [0] * 4, [25] * 20)
    assert alike is not None and mixed is not None and extreme is not None
    widths = [hi - lo for lo, hi in (alike, mixed, extreme)]
    assert widths[0] == 0.0 < widths[1] < widths[2]
    assert extreme[0] < 0.8 < extreme[1]
    # all-or-nothing layouts: far wider than a binomial interval over the 500 pooled episodes
    wilson = wilson_interval(400, 500)
    assert widths[2] > 2 * (wilson[1] - wilson[0])


def test_layout_interval_is_seeded_and_needs_two_layouts() -> None:
    data = ([3, 9, 5, 10, 0], [10] * 5)
    assert layout_interval(*data) == layout_interval(*data)
    # 10,000 resamples: another bootstrap seed moves the ends by Monte Carlo noise only
    a, b = layout_interval(*data, seed=1), layout_interval(*data, seed=2)
    assert a is not None and b is not None
    assert abs(a[0] - b[0]) <= 0.04 and abs(a[1] - b[1]) <= 0.04
    assert layout_interval([4], [10]) is None
    with pytest.raises(ValueError, match="successes <= episodes"):
        layout_interval([11, 2], [10, 10])
    with pytest.raises(ValueError, match="equal-length"):
        layout_interval([1, 2], [10])


def test_layout_interval_of_two_layouts_spans_their_rates() -> None:
    # resamples of two equal-size layouts: both from one (0.0 or 1.0) or one of each (0.5)
    low, high = layout_interval([0, 10], [10, 10], resamples=RESAMPLES)
    assert (low, high) == (0.0, 1.0)


def test_seed_layout_interval_collapses_and_widens_with_the_seeds() -> None:
    same = ([8, 8, 8], [10, 10, 10])
    assert seed_layout_interval([same, same, same]) == (0.8, 0.8)
    # the same layouts within each seed, but seeds that differ: only the seed level varies
    seeds = [([10, 10, 10], [10] * 3), ([5, 5, 5], [10] * 3), ([0, 0, 0], [10] * 3)]
    interval = seed_layout_interval(seeds)
    assert interval is not None and interval[0] < 0.3 and interval[1] > 0.7
    # pooling the three seeds' layouts as if they were one seed's hides most of that spread
    pooled = layout_interval([10] * 3 + [5] * 3 + [0] * 3, [10] * 9)
    assert pooled is not None and pooled[1] - pooled[0] < interval[1] - interval[0]


def test_seed_layout_interval_sees_the_layout_level_too() -> None:
    flat = [([5, 5, 5, 5], [10] * 4)] * 3
    varied = [([10, 0, 10, 0], [10] * 4)] * 3  # the same seed rate 0.5, layouts all or nothing
    assert seed_layout_interval(flat) == (0.5, 0.5)
    low, high = seed_layout_interval(varied) or (None, None)
    assert low is not None and high is not None and low < 0.4 and high > 0.6


def test_seed_layout_interval_takes_seeds_of_different_layout_counts() -> None:
    interval = seed_layout_interval([([1, 2], [2, 2]), ([2, 2, 2], [2, 2, 2])])
    assert interval is not None and 0.0 <= interval[0] <= interval[1] <= 1.0
    assert seed_layout_interval([([1, 2], [2, 2])]) is None
