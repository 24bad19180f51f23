"""The archive of opponents (checkpoints and scripts) and the record of each round's pool.

Both are plain JSON, written atomically (temp file in the same folder + ``os.replace``), and
compare equal exactly when they hold the same entries / rounds, so two runs with the same seed
can be compared: ``Archive.load(a) == Archive.load(b)``. They live side by side in a run's
folder as :data:`ARCHIVE_FILE` and :data:`HISTORY_FILE`.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

from uavspec.errors import UavspecError, did_you_mean
from uavspec.selfplay.config import SELF

ARCHIVE_FILE = "archive.json"
HISTORY_FILE = "pool_history.json"
FORMAT_VERSION = 1

Kind = Literal["learned", "script"]


@dataclass(frozen=True)
class ArchiveEntry:
    """One archived opponent.

    ``round`` is the training round it was archived at (0 for the initial entries), ``step``
    the learner's environment step then; ``performance`` its evaluated strength (higher is
    better; the trainer's measure, e.g. the win rate against a fixed test set); ``diversity``
    the sampling diversity k in [0, 1] of the round that produced it (Song et al. 2023,
    Definition 3; 0 for scripts and initial policies, which ran no PPO round); ``path`` its
    checkpoint file relative to the run folder ("" for scripts); ``parent`` the entry it was
    trained from, if any.
    """

    name: str
    round: int
    step: int
    performance: float
    diversity: float
    path: str
    kind: Kind = "learned"
    parent: str | None = None

    def __post_init__(self) -> None:
        if not self.name or self.name == SELF:
            raise UavspecError(f"name must be non-empty and not 'self', but got name={self.name!r}")
        if self.round < 0 or self.step < 0:
            raise UavspecError(
                f"round and step must be >= 0, but got round={self.round}, step={self.step}"
            )
        if not math.isfinite(self.performance):
            raise UavspecError(
                f"performance must be finite, but got performance={self.performance}"
            )
        if not 0.0 <= self.diversity <= 1.0:
            raise UavspecError(f"diversity must be in [0, 1], but got diversity={self.diversity}")
        if self.kind not in ("learned", "script"):
            raise UavspecError(f"kind must be 'learned' or 'script', but got kind={self.kind!r}")
        if self.kind == "learned" and not self.path:
            raise UavspecError(f"path must name the checkpoint of learned entry {self.name!r}")

    @classmethod
    def script(cls, name: str, round: int = 0) -> ArchiveEntry:
        """A scripted opponent as an entry: no checkpoint, step 0, performance and k 0."""
        return cls(name, round, 0, 0.0, 0.0, "", "script", None)


@dataclass
class Archive:
    """Archived opponents in the order they were added (rounds never decrease)."""

    entries: list[ArchiveEntry] = field(default_factory=list)

    def __post_init__(self) -> None:
        given, self.entries = self.entries, []
        for entry in given:
            self.add(entry)

    def add(self, entry: ArchiveEntry) -> None:
        """Append ``entry``; its name must be new and its round >= the last entry's."""
        if entry.name in self.names:
            raise UavspecError(f"name must be new to the archive, but got name={entry.name!r}")
        if self.entries and entry.round < self.entries[-1].round:
            raise UavspecError(
                f"round must be >= the last entry's ({self.entries[-1].round}), but got "
                f"round={entry.round} for {entry.name!r}"
            )
        self.entries.append(entry)

    @property
    def names(self) -> list[str]:
        return [e.name for e in self.entries]

    def __getitem__(self, name: str) -> ArchiveEntry:
        for entry in self.entries:
            if entry.name == name:
                return entry
        raise UavspecError(f"no archive entry {name!r}{did_you_mean(name, self.names)}")

    def __contains__(self, name: object) -> bool:
        return any(e.name == name for e in self.entries)

    def __len__(self) -> int:
        return len(self.entries)

    def __iter__(self) -> Iterator[ArchiveEntry]:
        return iter(self.entries)

    def learned(self) -> list[ArchiveEntry]:
        """The entries with a checkpoint (``kind == "learned"``), in order."""
        return [e for e in self.entries if e.kind == "learned"]

    def to_json(self) -> dict[str, Any]:
        return {"format": FORMAT_VERSION, "entries": [asdict(e) for e in self.entries]}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Archive:
        _check_format(data, "archive")
        try:
            return cls([ArchiveEntry(**e) for e in data["entries"]])
        except (KeyError, TypeError) as err:
            raise UavspecError(f"archive entries must be ArchiveEntry fields: {err}") from err

    def save(self, path: Path) -> Path:
        return write_json_atomic(path, self.to_json())

    @classmethod
    def load(cls, path: Path) -> Archive:
        return cls.from_json(read_json(path))


@dataclass(frozen=True)
class RoundRecord:
    """One round: its pool (names), the opponent of each game, and the archive decision
    (``archived`` None where the round made no attempt)."""

    round: int
    pool: tuple[str, ...]
    opponents: tuple[str, ...]
    archived: bool | None = None
    reason: str = ""


@dataclass
class PoolHistory:
    """Round by round pools and draws, saved beside the archive so reruns compare exactly."""

    rounds: list[RoundRecord] = field(default_factory=list)

    def record(
        self,
        round: int,
        pool: Sequence[str],
        opponents: Sequence[str],
        archived: bool | None = None,
        reason: str = "",
    ) -> RoundRecord:
        """Append a round (its number must exceed the last one's) and return its record."""
        if self.rounds and round <= self.rounds[-1].round:
            raise UavspecError(
                f"round must be > the last recorded ({self.rounds[-1].round}), but got round={round}"
            )
        rec = RoundRecord(round, tuple(pool), tuple(opponents), archived, reason)
        self.rounds.append(rec)
        return rec

    def pools(self) -> dict[int, tuple[str, ...]]:
        """round -> pool member names."""
        return {r.round: r.pool for r in self.rounds}

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT_VERSION,
            "rounds": [
                {**asdict(r), "pool": list(r.pool), "opponents": list(r.opponents)}
                for r in self.rounds
            ],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> PoolHistory:
        _check_format(data, "pool history")
        history = cls()
        try:
            for r in data["rounds"]:
                history.record(r["round"], r["pool"], r["opponents"], r["archived"], r["reason"])
        except (KeyError, TypeError) as err:
            raise UavspecError(f"pool history rounds must be RoundRecord fields: {err}") from err
        return history

    def save(self, path: Path) -> Path:
        return write_json_atomic(path, self.to_json())

    @classmethod
    def load(cls, path: Path) -> PoolHistory:
        return cls.from_json(read_json(path))


def write_json_atomic(path: Path, data: Any) -> Path:
    """Write ``data`` as JSON via a temp file in ``path``'s folder and ``os.replace``: a reader
    sees the old file or the new one, never half of one (no NaN or inf allowed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=1, allow_nan=False)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def read_json(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise UavspecError(f"{str(path)!r} does not exist")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise UavspecError(f"{str(path)!r} is not valid JSON: {err}") from err
    if not isinstance(data, dict):
        raise UavspecError(f"{str(path)!r} must hold a JSON object")
    return data


def _check_format(data: dict[str, Any], what: str) -> None:
    if data.get("format") != FORMAT_VERSION:
        raise UavspecError(
            f"{what} format must be {FORMAT_VERSION}, but got format={data.get('format')!r}"
        )
