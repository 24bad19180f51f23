"""The ``self_play`` spec section: who the learner plays each round and what gets archived.

Song et al. (2023, Sec. 1.4) archive the current policy when it beats every opponent of the
pool or when its sampling diversity k (Definition 3) exceeds the pool's best, and draw the pool
as PB-n (the n archived models of best performance) plus DB-n (the n of best k). The baselines
are their PB-2n and DB-2n (Table 2), the newest model only, the whole archive uniformly, and
ML-Agents' ghost trainer (Unity-Technologies/ml-agents,
``ml-agents/mlagents/trainers/ghost/trainer.py``, ``_swap_snapshots``): with probability
``play_against_latest_model_ratio`` the current policy itself, else a uniform draw over the last
``window`` snapshots. ML-Agents' ``save_steps`` is :attr:`SelfPlay.archive_every` here (in
rounds, and an attempt only archives under :attr:`SelfPlay.archive_when`); its ``swap_steps``
is one round (the opponents are drawn anew every round); its ``team_change`` has no
counterpart: the game is symmetric and both sides share one learner.

>>> SelfPlay().opponents, SelfPlay().pool.size
('pb_db', 6)
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from uavspec.spec.base import Probability, StrictModel

Strategy = Literal["pb_db", "performance", "diversity", "latest", "uniform", "window", "scripted"]
"""How a round's opponents are chosen (see :attr:`SelfPlay.opponents`)."""

POOL_STRATEGIES: tuple[str, ...] = ("pb_db", "performance", "diversity")
"""Strategies whose pool is chosen by performance and/or diversity (size ``pb + db``)."""

SELF = "self"
"""The opponent name meaning the current learner itself (the ``window`` strategy's latest)."""

PRETRAINED = "pretrained"
"""An initial archive entry: the behaviour-cloned policy the learner starts from."""

SCRATCH = "scratch"
"""An initial archive entry: the learner's randomly initialised policy."""

ArchiveWhen = Literal["beats_pool_or_more_diverse", "beats_pool", "every_round"]
Side = Literal["both", "above", "below"]
DiversityEpoch = Literal["last", "all", "first"]


class PoolSize(StrictModel):
    """n for PB-n and DB-n (Song et al. 2023, Sec. 1.4)."""

    pb: int = Field(3, ge=0, le=1000, description="n of PB-n: best-performance members.")
    db: int = Field(3, ge=0, le=1000, description="n of DB-n: best-diversity members.")

    @property
    def size(self) -> int:
        """Members of a full pool; ``performance`` / ``diversity`` take this many by one
        criterion (PB-2n / DB-2n)."""
        return self.pb + self.db


class SelfPlay(StrictModel):
    """Opponents per round, the archive's start and its rules (Song et al. 2023, Sec. 1.4)."""

    opponents: Strategy = Field(
        "pb_db",
        description=(
            "pb_db: PB-n + DB-n (the paper); performance: PB-2n; diversity: DB-2n; latest: the "
            "newest archived only; uniform: uniform over the whole archive; window: ML-Agents "
            "(the current learner with probability play_latest_ratio, else uniform over the "
            "last `window` archived); scripted: scripted opponents only."
        ),
    )
    pool: PoolSize = Field(
        default_factory=PoolSize,
        description="PB-n and DB-n sizes; performance / diversity take pb + db by one criterion.",
    )
    window: int = Field(
        10, ge=1, le=100_000, description="window: the last this many archived (ML-Agents: 10)."
    )
    play_latest_ratio: Probability = Field(
        0.5,
        description="window: share of games against the current learner itself (ML-Agents: 0.5).",
    )
    scripted_share: Probability = Field(
        0.0,
        description="Share of each round's games against the scripted opponents of `scripts`.",
    )
    scripts: list[str] = Field(
        default_factory=list,
        description="Names of the scripted opponents this run may play (fixed order).",
    )
    initial: list[str] = Field(
        default_factory=lambda: [PRETRAINED],
        description=(
            "The archive's first entries, in order: 'pretrained' (the behaviour-cloned policy), "
            "'scratch' (the initial random policy) or names of `scripts`."
        ),
    )
    beat_win_rate: float = Field(
        0.55,
        gt=0,
        le=1,
        description="Win rate against an opponent that counts as beating it (draws count half).",
    )
    archive_when: ArchiveWhen = Field(
        "beats_pool_or_more_diverse",
        description=(
            "beats_pool_or_more_diverse: the paper's rule; beats_pool: beating every pool member "
            "only; every_round: archive every attempt."
        ),
    )
    archive_every: int = Field(
        1, ge=1, le=1_000_000, description="Rounds between two archive attempts."
    )
    evaluation_games: int = Field(
        20, ge=1, le=1_000_000, description="Games per pool member to decide beating it."
    )
    diversity_ratio_side: Side = Field(
        "both",
        description=(
            "Ratios that make a sample with A < 0 unordinary: both: r outside (1-ε, 1+ε) "
            "(the paper); above: r >= 1+ε only; below: r <= 1-ε only."
        ),
    )
    diversity_epoch: DiversityEpoch = Field(
        "last",
        description=(
            "PPO epochs whose samples give a round's k: last (as the PPO trainer logs it), "
            "all, or first."
        ),
    )

    @model_validator(mode="after")
    def _consistent(self) -> SelfPlay:
        if self.opponents in POOL_STRATEGIES and self.pool.size == 0:
            raise ValueError(
                f"pool.pb + pool.db must be >= 1 for opponents={self.opponents!r}, but got "
                f"pool.pb={self.pool.pb}, pool.db={self.pool.db}"
            )
        if self.opponents == "pb_db" and (self.pool.pb == 0 or self.pool.db == 0):
            raise ValueError(
                "pool.pb and pool.db must both be >= 1 for opponents='pb_db' (else use "
                f"'performance' or 'diversity'), but got pool.pb={self.pool.pb}, "
                f"pool.db={self.pool.db}"
            )
        needs_scripts = self.opponents == "scripted" or self.scripted_share > 0
        if needs_scripts and not self.scripts:
            raise ValueError(
                "scripts must name at least one scripted opponent for "
                f"opponents={self.opponents!r}, scripted_share={self.scripted_share}, "
                f"but got scripts={self.scripts}"
            )
        _unique("scripts", self.scripts)
        reserved = {SELF, PRETRAINED, SCRATCH} & set(self.scripts)
        if reserved:
            raise ValueError(
                f"scripts must not use the reserved names 'self', 'pretrained', 'scratch', "
                f"but got scripts={self.scripts}"
            )
        _unique("initial", self.initial)
        if not self.initial and self.opponents != "scripted":
            raise ValueError(
                f"initial must name at least one entry for opponents={self.opponents!r}, "
                f"but got initial={self.initial}"
            )
        unknown = [n for n in self.initial if n not in (PRETRAINED, SCRATCH, *self.scripts)]
        if unknown:
            raise ValueError(
                "initial must hold 'pretrained', 'scratch' or names of scripts, but got "
                f"initial={self.initial} (unknown: {unknown}; scripts={self.scripts})"
            )
        return self


def _unique(field: str, names: list[str]) -> None:
    if any(not n for n in names) or len(set(names)) != len(names):
        raise ValueError(f"{field} must be distinct non-empty names, but got {field}={names}")
