"""Opponent pools and each round's draw of opponents, as pure functions of the archive.

Rankings (PB-n by ``performance``, DB-n by ``diversity``, both descending) break ties by
**later archive position first** (later round first; within a round, the later added): of two
equally good models the newer one is kept, the one trained furthest. PB-n + DB-n (Song et al.
2023, Sec. 1.4) is PB-n, then the next DB members in diversity order skipping those already in
PB-n, so a model best by both counts once and the pool still has ``pb + db`` members (or the
whole archive, where it holds fewer).

Names in a pool are archive entries, except under ``scripted`` (the config's scripts). A draw
may also name :data:`~uavspec.selfplay.config.SELF`, the current learner.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Sequence

import numpy as np

from uavspec.errors import UavspecError, did_you_mean
from uavspec.selfplay.archive import Archive, ArchiveEntry
from uavspec.selfplay.config import SELF, SelfPlay


def _ranked(archive: Archive, key: Callable[[ArchiveEntry], float]) -> list[str]:
    """Names by ``key`` descending; ties: later archive position first."""
    order = sorted(range(len(archive)), key=lambda i: (-key(archive.entries[i]), -i))
    return [archive.entries[i].name for i in order]


def performance_best(archive: Archive, n: int) -> list[str]:
    """PB-n: the ``n`` entries of best performance, best first (fewer if the archive is)."""
    _check_n("n", n)
    return _ranked(archive, lambda e: e.performance)[:n]


def diversity_best(archive: Archive, n: int) -> list[str]:
    """DB-n: the ``n`` entries of largest sampling diversity k, largest first."""
    _check_n("n", n)
    return _ranked(archive, lambda e: e.diversity)[:n]


def pb_db_pool(archive: Archive, pb: int, db: int) -> list[str]:
    """PB-``pb`` then the ``db`` best by diversity not already in it: ``min(pb + db,
    len(archive))`` distinct names, performance members first."""
    _check_n("pb", pb)
    _check_n("db", db)
    pool = performance_best(archive, pb)
    size = len(pool) + db
    for name in _ranked(archive, lambda e: e.diversity):
        if len(pool) == size:
            break
        if name not in pool:
            pool.append(name)
    return pool


def pool_for(config: SelfPlay, archive: Archive) -> list[str]:
    """The round's pool under ``config.opponents``, in a fixed order.

    pb_db: :func:`pb_db_pool`; performance / diversity: PB-(pb+db) / DB-(pb+db); latest: the
    last entry; uniform: the whole archive in order; window: the last ``window`` entries in
    order (the current learner, :data:`SELF`, is drawn besides them); scripted: the scripts.
    Empty for an empty archive (except under ``scripted``).
    """
    strategy, n = config.opponents, config.pool.size
    if strategy == "scripted":
        return list(config.scripts)
    if strategy == "pb_db":
        return pb_db_pool(archive, config.pool.pb, config.pool.db)
    if strategy == "performance":
        return performance_best(archive, n)
    if strategy == "diversity":
        return diversity_best(archive, n)
    names = archive.names
    if strategy == "latest":
        return names[-1:]
    if strategy == "uniform":
        return names
    return names[-config.window :]  # window


def pool_entries(config: SelfPlay, archive: Archive) -> list[ArchiveEntry]:
    """:func:`pool_for` as entries (for :func:`~uavspec.selfplay.archiving.archive_decision`);
    a script not in the archive is :meth:`ArchiveEntry.script`."""
    return [
        archive[n] if n in archive else ArchiveEntry.script(n) for n in pool_for(config, archive)
    ]


def scripted_games(config: SelfPlay, num_games: int) -> int:
    """Games of a round against scripts: all under ``scripted``, else ``scripted_share *
    num_games`` rounded half up."""
    if config.opponents == "scripted":
        return num_games
    return min(num_games, math.floor(config.scripted_share * num_games + 0.5))


def draw_opponents(
    config: SelfPlay,
    archive: Archive,
    num_games: int,
    rng: np.random.Generator,
    *,
    scripts: Collection[str] | None = None,
) -> list[str]:
    """One opponent name per game of a round (length ``num_games``), deterministic given
    ``rng``'s state.

    The scripted share (:func:`scripted_games`) comes first, spread evenly over
    ``config.scripts`` in their order (``np.array_split``: the first get one game more). The
    other games: pool strategies and latest spread them the same way over :func:`pool_for`,
    so every member plays (``rng`` untouched); uniform draws each game uniformly from the
    archive; window draws each game :data:`SELF` with probability ``play_latest_ratio``,
    else uniformly from the last ``window`` entries. With an empty pool every such game is
    :data:`SELF` (plain self-play). (ML-Agents' ghost trainer draws one snapshot per swap for
    all its environments; here each game draws its own, so one round already mixes opponents
    at the ratio.) ``scripts``, if given, are the scripted opponents the caller
    can play (e.g. its registry's names); each of ``config.scripts`` must be among them.
    """
    if num_games < 0:
        raise UavspecError(f"num_games must be >= 0, but got num_games={num_games}")
    if scripts is not None:
        for name in config.scripts:
            if name not in scripts:
                raise UavspecError(
                    f"scripts must hold every config.scripts name, but got no {name!r}"
                    f"{did_you_mean(name, scripts)}"
                )
    n_scripted = scripted_games(config, num_games)
    opponents = spread(config.scripts, n_scripted)
    rest = num_games - n_scripted
    pool = [] if config.opponents == "scripted" else pool_for(config, archive)
    if not pool:
        return opponents + [SELF] * rest
    if config.opponents == "uniform":
        return opponents + [pool[i] for i in rng.integers(len(pool), size=rest)]
    if config.opponents == "window":
        latest = rng.random(rest) < config.play_latest_ratio
        picks = rng.integers(len(pool), size=rest)
        return opponents + [SELF if s else pool[i] for s, i in zip(latest, picks, strict=True)]
    return opponents + spread(pool, rest)


def spread(names: Sequence[str], games: int) -> list[str]:
    """``games`` games over ``names`` in contiguous blocks, in order, sizes as
    ``np.array_split`` (the first get one more)."""
    if games == 0:
        return []
    if not names:
        raise UavspecError("names must not be empty when games are to be spread over them")
    sizes = [len(block) for block in np.array_split(np.arange(games), len(names))]
    return [name for name, size in zip(names, sizes, strict=True) for _ in range(size)]


def _check_n(field: str, n: int) -> None:
    if n < 0:
        raise UavspecError(f"{field} must be >= 0, but got {field}={n}")
