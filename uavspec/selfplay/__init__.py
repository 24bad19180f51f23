"""Self-play as data (Song et al. 2023, Sec. 1.4): the ``self_play`` spec section, the archive
of opponents, the pools (PB-n + DB-n and baselines), the archive rule and each round's draw.

Pure Python / numpy, no torch: a trainer calls it once per round, roughly::

    archive = initial_archive(cfg, {"pretrained": "bc/checkpoint.pt"})
    for rnd in range(1, rounds + 1):
        pool = pool_for(cfg, archive)
        opponents = draw_opponents(cfg, archive, num_games, rng)   # train against these
        ok, why = None, ""
        if archive_due(cfg, rnd):
            ok, why = archive_decision(cfg, win_rates, k, pool_entries(cfg, archive))
            if ok:
                archive.add(ArchiveEntry(f"round_{rnd}", rnd, step, perf, k, path))
        history.record(rnd, pool, opponents, ok, why)
"""

from uavspec.selfplay.archive import (
    ARCHIVE_FILE,
    HISTORY_FILE,
    Archive,
    ArchiveEntry,
    PoolHistory,
    RoundRecord,
)
from uavspec.selfplay.archiving import archive_decision, archive_due, initial_archive
from uavspec.selfplay.config import SELF, PoolSize, SelfPlay
from uavspec.selfplay.diversity import epoch_diversity, sampling_diversity, unordinary_mask
from uavspec.selfplay.pools import (
    diversity_best,
    draw_opponents,
    pb_db_pool,
    performance_best,
    pool_entries,
    pool_for,
    scripted_games,
)

__all__ = [
    "ARCHIVE_FILE",
    "HISTORY_FILE",
    "SELF",
    "Archive",
    "ArchiveEntry",
    "PoolHistory",
    "PoolSize",
    "RoundRecord",
    "SelfPlay",
    "archive_decision",
    "archive_due",
    "diversity_best",
    "draw_opponents",
    "epoch_diversity",
    "initial_archive",
    "pb_db_pool",
    "performance_best",
    "pool_entries",
    "pool_for",
    "sampling_diversity",
    "scripted_games",
    "unordinary_mask",
]
