"""A simulated self-play loop (random win rates and k from a seeded rng, no training): the same
seed gives the same archive and pool history, another seed another."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from uavspec.selfplay import (
    ARCHIVE_FILE,
    HISTORY_FILE,
    Archive,
    ArchiveEntry,
    PoolHistory,
    SelfPlay,
    archive_decision,
    archive_due,
    draw_opponents,
    initial_archive,
    pool_entries,
    pool_for,
)

CONFIG = SelfPlay(
    pool={"pb": 2, "db": 2},
    scripts=["rule_aa"],
    scripted_share=0.125,
    initial=["pretrained", "rule_aa"],
)


def simulate(seed: int, rounds: int = 30, games: int = 16) -> tuple[Archive, PoolHistory]:
    rng = np.random.default_rng(seed)
    archive = initial_archive(CONFIG, {"pretrained": "bc.pt"})
    history = PoolHistory()
    for rnd in range(1, rounds + 1):
        pool = pool_for(CONFIG, archive)
        opponents = draw_opponents(CONFIG, archive, games, rng)
        archived, reason = None, ""
        if archive_due(CONFIG, rnd):
            win_rates = {name: float(rng.uniform(0.3, 0.8)) for name in pool}
            k = float(rng.uniform(0.0, 0.3))
            archived, reason = archive_decision(CONFIG, win_rates, k, pool_entries(CONFIG, archive))
            if archived:
                perf = float(rng.uniform())
                archive.add(ArchiveEntry(f"round_{rnd}", rnd, 100 * rnd, perf, k, f"r{rnd}.pt"))
        history.record(rnd, pool, opponents, archived, reason)
    return archive, history


def test_same_seed_same_history(tmp_path: Path) -> None:
    archive, history = simulate(0)
    again_archive, again_history = simulate(0)
    assert history == again_history and archive == again_archive
    other_archive, other_history = simulate(1)
    assert history != other_history and archive != other_archive
    # the loop exercised both rules and pools that change over time
    reasons = {r.reason.split(":")[0] for r in history.rounds}
    assert {"beats pool", "more diverse", "no"} <= reasons
    assert len({r.pool for r in history.rounds}) > 3
    assert all(r.opponents[:2] == ("rule_aa", "rule_aa") for r in history.rounds)
    assert all(
        len(r.pool) == min(4, n) for r, n in zip(history.rounds, _sizes(history), strict=True)
    )
    # what a rerun saves compares equal to the first run's files
    history.save(tmp_path / "a" / HISTORY_FILE)
    again_history.save(tmp_path / "b" / HISTORY_FILE)
    archive.save(tmp_path / "a" / ARCHIVE_FILE)
    assert (tmp_path / "a" / HISTORY_FILE).read_bytes() == (
        tmp_path / "b" / HISTORY_FILE
    ).read_bytes()
    assert Archive.load(tmp_path / "a" / ARCHIVE_FILE) == again_archive


def _sizes(history: PoolHistory) -> list[int]:
    """Archive size at the start of each round: 2 initial entries plus those archived before."""
    sizes, n = [], 2
    for r in history.rounds:
        sizes.append(n)
        n += bool(r.archived)
    return sizes
