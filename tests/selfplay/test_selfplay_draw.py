"""Each round's opponents: even spreads over pools, the scripted share first, seeded draws for
uniform and window (ML-Agents' play_against_latest_model_ratio)."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
from selfplay_archives import synthetic_archive

from uavspec.errors import UavspecError
from uavspec.selfplay import SELF, Archive, SelfPlay, draw_opponents, scripted_games

SCRIPTS = ["rule_aa", "rule_ad"]


def _config(**fields: object) -> SelfPlay:
    return SelfPlay.model_validate({"pool": {"pb": 2, "db": 2}, "scripts": SCRIPTS, **fields})


def test_pool_games_spread_evenly_without_touching_the_rng() -> None:
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    drawn = draw_opponents(_config(), synthetic_archive(), 10, rng)
    # pool c e d b; 10 games -> blocks of 3 3 2 2 (array_split), in pool order
    assert drawn == ["c"] * 3 + ["e"] * 3 + ["d"] * 2 + ["b"] * 2
    assert rng.bit_generator.state == before
    assert draw_opponents(_config(), synthetic_archive(), 3, rng) == ["c", "e", "d"]
    assert draw_opponents(_config(), synthetic_archive(), 0, rng) == []
    latest = draw_opponents(_config(opponents="latest"), synthetic_archive(), 4, rng)
    assert latest == ["f"] * 4


def test_scripted_share_comes_first() -> None:
    config = _config(scripted_share=0.25)
    assert scripted_games(config, 10) == 3  # 2.5 rounded half up
    drawn = draw_opponents(config, synthetic_archive(), 10, np.random.default_rng(0))
    assert drawn == ["rule_aa", "rule_aa", "rule_ad", "c", "c", "e", "e", "d", "d", "b"]
    assert scripted_games(_config(scripted_share=0.3), 64) == 19
    only = draw_opponents(_config(opponents="scripted"), Archive(), 5, np.random.default_rng(0))
    assert only == ["rule_aa"] * 3 + ["rule_ad"] * 2
    everything = draw_opponents(
        _config(scripted_share=1.0), synthetic_archive(), 4, np.random.default_rng(0)
    )
    assert everything == ["rule_aa"] * 2 + ["rule_ad"] * 2


def test_uniform_is_seeded_and_covers_the_archive() -> None:
    config, archive = _config(opponents="uniform"), synthetic_archive()
    first = draw_opponents(config, archive, 600, np.random.default_rng(7))
    assert first == draw_opponents(config, archive, 600, np.random.default_rng(7))
    assert first != draw_opponents(config, archive, 600, np.random.default_rng(8))
    counts = Counter(first)
    assert set(counts) == set(archive.names)
    assert all(70 <= c <= 130 for c in counts.values())  # 100 expected each


@pytest.mark.parametrize("ratio", [0.0, 0.3, 0.8, 1.0])
def test_window_plays_the_learner_at_play_latest_ratio(ratio: float) -> None:
    config = _config(opponents="window", window=3, play_latest_ratio=ratio)
    drawn = draw_opponents(config, synthetic_archive(), 10_000, np.random.default_rng(11))
    assert drawn == draw_opponents(config, synthetic_archive(), 10_000, np.random.default_rng(11))
    counts = Counter(drawn)
    assert set(counts) <= {SELF, "d", "e", "f"}  # the last 3 archived, or the learner
    assert abs(counts[SELF] / 10_000 - ratio) < 0.02
    for name in ("d", "e", "f"):
        assert abs(counts[name] / 10_000 - (1 - ratio) / 3) < 0.02


def test_an_empty_pool_is_plain_self_play() -> None:
    for strategy in ("pb_db", "uniform", "window"):
        drawn = draw_opponents(_config(opponents=strategy), Archive(), 3, np.random.default_rng(0))
        assert drawn == [SELF] * 3


def test_scripts_must_be_known_to_the_caller() -> None:
    config, archive = _config(scripted_share=0.5), synthetic_archive()
    assert (
        len(
            draw_opponents(
                config, archive, 4, np.random.default_rng(0), scripts=["rule_aa", "rule_ad", "x"]
            )
        )
        == 4
    )
    with pytest.raises(UavspecError, match="no 'rule_ad'; did you mean 'rule_adv'"):
        draw_opponents(
            config, archive, 4, np.random.default_rng(0), scripts=["rule_aa", "rule_adv"]
        )
    with pytest.raises(UavspecError, match="num_games must be >= 0"):
        draw_opponents(config, archive, -1, np.random.default_rng(0))
