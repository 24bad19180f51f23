"""When the current policy joins the archive, and what the archive starts with.

Song et al. (2023, Sec. 1.4): "if the current policy model can defeat the above 2n models, or
the sampling diversity of the current model is better than that of the best-n candidate model,
archive the current policy". Here *defeat* is a win rate of at least ``beat_win_rate`` over
``evaluation_games`` games against each pool member, and *better diversity* is a k strictly
above the largest k in the pool. Scripted opponents of the scripted share are not pool members
and do not take part in the decision.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

from uavspec.errors import UavspecError
from uavspec.selfplay.archive import Archive, ArchiveEntry
from uavspec.selfplay.config import PRETRAINED, SCRATCH, SelfPlay


def archive_due(config: SelfPlay, round: int) -> bool:
    """Whether round ``round`` (counted from 1) makes an archive attempt: every
    ``archive_every``-th round."""
    if round < 1:
        raise UavspecError(f"round must be >= 1, but got round={round}")
    return round % config.archive_every == 0


def archive_decision(
    config: SelfPlay,
    candidate_win_rates: Mapping[str, float],
    candidate_k: float,
    pool: Sequence[ArchiveEntry],
) -> tuple[bool, str]:
    """(archive?, why): ``"every round"``, ``"empty pool"``, ``"beats pool"``, ``"more diverse:
    k=0.31 > 0.27"`` or ``"no"``.

    ``candidate_win_rates`` maps each pool member's name to the candidate's win rate against it
    in [0, 1] (it must hold every member); ``candidate_k`` is the candidate's round's sampling
    diversity. Beating the pool is tried first, so a candidate that does both reads "beats pool".
    """
    if config.archive_when == "every_round":
        return True, "every round"
    if not pool:
        return True, "empty pool"
    missing = [m.name for m in pool if m.name not in candidate_win_rates]
    if missing:
        raise UavspecError(
            f"candidate_win_rates must hold every pool member, but got none for {missing}"
        )
    if all(candidate_win_rates[m.name] >= config.beat_win_rate for m in pool):
        return True, "beats pool"
    best_k = max(m.diversity for m in pool)
    if config.archive_when == "beats_pool_or_more_diverse" and candidate_k > best_k:
        return True, f"more diverse: k={candidate_k:.2f} > {best_k:.2f}"
    return False, "no"


def initial_archive(
    config: SelfPlay,
    paths: Mapping[str, str],
    performance: Mapping[str, float] | None = None,
) -> Archive:
    """The archive before round 1: one round-0 entry per ``config.initial`` name, in order.

    ``"pretrained"`` and ``"scratch"`` are learned entries whose checkpoint file (relative to
    the run folder) ``paths`` must give; script names are :meth:`ArchiveEntry.script`.
    ``performance`` (name -> value, default 0) seeds PB-n's ranking; every k is 0 (no PPO round
    produced them).
    """
    scores = performance or {}
    entries = []
    for name in config.initial:
        if name in (PRETRAINED, SCRATCH):
            if name not in paths:
                raise UavspecError(
                    f"paths must give the checkpoint of initial entry {name!r}, but got "
                    f"paths={dict(paths)}"
                )
            entries.append(ArchiveEntry(name, 0, 0, scores.get(name, 0.0), 0.0, paths[name]))
        else:
            script = ArchiveEntry.script(name)
            entries.append(replace(script, performance=scores.get(name, 0.0)))
    return Archive(entries)
