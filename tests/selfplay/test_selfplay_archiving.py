"""The archive rule (Song et al. 2023, Sec. 1.4): beats every pool member, or more diverse."""

from __future__ import annotations

import pytest
from selfplay_archives import synthetic_archive

from uavspec.errors import UavspecError
from uavspec.selfplay import ArchiveEntry, SelfPlay, archive_decision, archive_due, initial_archive

POOL = [synthetic_archive()["b"], synthetic_archive()["e"]]  # k 0.3 and 0.5


def test_beats_every_member() -> None:
    # 0.55 exactly counts as beating
    assert archive_decision(SelfPlay(), {"b": 0.9, "e": 0.55}, 0.0, POOL) == (True, "beats pool")
    # beating wins over diversity in the reason
    assert archive_decision(SelfPlay(), {"b": 0.9, "e": 0.6}, 0.9, POOL) == (True, "beats pool")


def test_more_diverse_than_the_pools_best_k() -> None:
    win_rates = {"b": 0.9, "e": 0.54}
    assert archive_decision(SelfPlay(), win_rates, 0.61, POOL) == (
        True,
        "more diverse: k=0.61 > 0.50",
    )
    assert archive_decision(SelfPlay(), win_rates, 0.5, POOL) == (False, "no")  # strictly above
    assert archive_decision(SelfPlay(), win_rates, 0.4, POOL) == (False, "no")


def test_other_rules_and_the_empty_pool() -> None:
    win_rates = {"b": 0.9, "e": 0.54}
    beats_only = SelfPlay(archive_when="beats_pool")
    assert archive_decision(beats_only, win_rates, 0.9, POOL) == (False, "no")
    assert archive_decision(beats_only, {"b": 0.6, "e": 0.6}, 0.0, POOL) == (True, "beats pool")
    strict = SelfPlay(beat_win_rate=0.95)
    assert archive_decision(strict, {"b": 0.9, "e": 0.9}, 0.0, POOL) == (False, "no")
    every = SelfPlay(archive_when="every_round")
    assert archive_decision(every, {}, 0.0, POOL) == (True, "every round")
    assert archive_decision(SelfPlay(), {}, 0.0, []) == (True, "empty pool")
    with pytest.raises(UavspecError, match=r"none for \['e'\]"):
        archive_decision(SelfPlay(), {"b": 0.9}, 0.0, POOL)


def test_archive_due_every_n_rounds() -> None:
    config = SelfPlay(archive_every=3)
    assert [r for r in range(1, 10) if archive_due(config, r)] == [3, 6, 9]
    assert all(archive_due(SelfPlay(), r) for r in range(1, 5))
    with pytest.raises(UavspecError, match="round must be >= 1"):
        archive_due(config, 0)


def test_initial_archive() -> None:
    config = SelfPlay(initial=["pretrained", "rule_aa", "scratch"], scripts=["rule_aa"])
    archive = initial_archive(
        config, {"pretrained": "bc/checkpoint.pt", "scratch": "init.pt"}, {"pretrained": 0.4}
    )
    assert archive.names == ["pretrained", "rule_aa", "scratch"]
    assert archive["pretrained"] == ArchiveEntry("pretrained", 0, 0, 0.4, 0.0, "bc/checkpoint.pt")
    assert archive["rule_aa"] == ArchiveEntry.script("rule_aa")
    assert [e.name for e in archive.learned()] == ["pretrained", "scratch"]
    with pytest.raises(
        UavspecError, match="paths must give the checkpoint of initial entry 'scratch'"
    ):
        initial_archive(config, {"pretrained": "bc.pt"})
