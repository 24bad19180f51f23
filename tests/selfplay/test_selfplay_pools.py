"""PB-n, DB-n, their union's tie rules and every strategy's pool on a hand-ranked archive."""

from __future__ import annotations

import pytest
from selfplay_archives import entry, synthetic_archive

from uavspec.errors import UavspecError
from uavspec.selfplay import (
    Archive,
    ArchiveEntry,
    SelfPlay,
    diversity_best,
    pb_db_pool,
    performance_best,
    pool_entries,
    pool_for,
)


def test_performance_and_diversity_rankings() -> None:
    archive = synthetic_archive()
    assert performance_best(archive, 6) == ["c", "e", "d", "b", "f", "a"]
    assert diversity_best(archive, 6) == ["e", "d", "b", "f", "c", "a"]
    assert performance_best(archive, 2) == ["c", "e"]
    assert diversity_best(archive, 2) == ["e", "d"]
    assert performance_best(archive, 10) == performance_best(archive, 6)
    assert performance_best(archive, 0) == []
    assert performance_best(Archive(), 3) == []
    with pytest.raises(UavspecError, match="n must be >= 0"):
        performance_best(archive, -1)


def test_ties_prefer_the_later_entry_within_a_round_too() -> None:
    # same round, same values: the one added later ranks first
    archive = Archive([entry("x", 2, 0.5, 0.2), entry("y", 2, 0.5, 0.2), entry("z", 2, 0.4, 0.2)])
    assert performance_best(archive, 3) == ["y", "x", "z"]
    assert diversity_best(archive, 3) == ["z", "y", "x"]


def test_pb_db_union_fills_with_the_next_most_diverse() -> None:
    archive = synthetic_archive()
    # PB-2 = c e; DB-2 = e d, but e is in PB: the next by diversity, d then b
    assert pb_db_pool(archive, 2, 2) == ["c", "e", "d", "b"]
    assert pb_db_pool(archive, 1, 2) == ["c", "e", "d"]
    assert pb_db_pool(archive, 2, 1) == ["c", "e", "d"]
    assert pb_db_pool(archive, 3, 3) == ["c", "e", "d", "b", "f", "a"]
    assert pb_db_pool(archive, 0, 2) == ["e", "d"]
    assert pb_db_pool(archive, 2, 0) == ["c", "e"]
    # a small archive: all of it, PB first, once each
    assert pb_db_pool(archive, 5, 5) == ["c", "e", "d", "b", "f", "a"]
    small = Archive([entry("p", 0, 0.3, 0.9)])
    assert pb_db_pool(small, 2, 2) == ["p"]


@pytest.mark.parametrize(
    ("strategy", "expected"),
    [
        ("pb_db", ["c", "e", "d", "b"]),
        ("performance", ["c", "e", "d", "b"]),
        ("diversity", ["e", "d", "b", "f"]),
        ("latest", ["f"]),
        ("uniform", ["a", "b", "c", "d", "e", "f"]),
        ("window", ["d", "e", "f"]),
        ("scripted", ["rule_aa", "rule_ad"]),
    ],
)
def test_pool_for_every_strategy(strategy: str, expected: list[str]) -> None:
    config = SelfPlay.model_validate(
        {
            "opponents": strategy,
            "pool": {"pb": 2, "db": 2},
            "window": 3,
            "scripts": ["rule_aa", "rule_ad"],
        }
    )
    assert pool_for(config, synthetic_archive()) == expected


def test_pool_for_a_pb_3_db_1_and_an_empty_archive() -> None:
    config = SelfPlay(pool={"pb": 3, "db": 1})
    assert pool_for(config, synthetic_archive()) == ["c", "e", "d", "b"]
    assert SelfPlay(opponents="performance", pool={"pb": 3, "db": 1}).pool.size == 4
    for strategy in ("pb_db", "performance", "diversity", "latest", "uniform", "window"):
        assert pool_for(SelfPlay(opponents=strategy), Archive()) == []


def test_pool_entries_stand_in_for_scripts() -> None:
    config = SelfPlay(opponents="scripted", scripts=["rule_aa"], initial=[])
    assert pool_entries(config, Archive()) == [ArchiveEntry.script("rule_aa")]
    archive = synthetic_archive()
    assert [e.name for e in pool_entries(SelfPlay(), archive)] == pool_for(SelfPlay(), archive)
    assert pool_entries(SelfPlay(), archive)[0] is archive["c"]
