"""The archive and the pool history: order rules, look-ups, JSON round trips, atomic saves."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from selfplay_archives import entry, synthetic_archive

from uavspec.errors import UavspecError
from uavspec.selfplay import ARCHIVE_FILE, HISTORY_FILE, Archive, ArchiveEntry, PoolHistory


def test_archive_rules_and_lookups() -> None:
    archive = synthetic_archive()
    archive.add(entry("g", 5, 0.3, 0.1))
    assert archive.names[-1] == "g" and len(archive) == 7 and "g" in archive
    with pytest.raises(UavspecError, match="name must be new"):
        archive.add(entry("g", 6, 0.3, 0.1))
    with pytest.raises(UavspecError, match=r"round must be >= the last entry's \(5\)"):
        archive.add(entry("h", 4, 0.3, 0.1))
    with pytest.raises(UavspecError, match="did you mean 'g'"):
        archive["gg"]
    mixed = Archive([ArchiveEntry.script("rule_aa"), entry("x", 1, 0.0, 0.0)])
    assert [e.name for e in mixed.learned()] == ["x"]


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"name": "self"}, "not 'self'"),
        ({"round": -1}, "round and step must be >= 0"),
        ({"performance": float("nan")}, "performance must be finite"),
        ({"diversity": 1.5}, r"diversity must be in \[0, 1\]"),
        ({"kind": "human"}, "kind must be 'learned' or 'script'"),
        ({"path": ""}, "path must name the checkpoint"),
    ],
)
def test_entry_validation(fields: dict[str, object], message: str) -> None:
    base: dict[str, object] = {
        "name": "x",
        "round": 1,
        "step": 10,
        "performance": 0.5,
        "diversity": 0.1,
        "path": "x.pt",
        "kind": "learned",
        "parent": None,
    }
    with pytest.raises(UavspecError, match=message):
        ArchiveEntry(**{**base, **fields})  # type: ignore[arg-type]


def test_json_round_trip(tmp_path: Path) -> None:
    archive = synthetic_archive()
    archive.add(ArchiveEntry("g", 7, 7000, 1 / 3, 0.123456789, "archive/g.pt", "learned", "e"))
    archive.add(ArchiveEntry.script("rule_aa", round=7))
    assert Archive.from_json(json.loads(json.dumps(archive.to_json()))) == archive
    path = archive.save(tmp_path / ARCHIVE_FILE)
    assert Archive.load(path) == archive
    assert Archive.load(path)["g"].performance == 1 / 3  # exact floats

    history = PoolHistory()
    history.record(1, ["a", "b"], ["a", "b", "self"], True, "beats pool")
    history.record(3, ["a"], ["a"])
    saved = history.save(tmp_path / HISTORY_FILE)
    assert PoolHistory.load(saved) == history
    assert PoolHistory.load(saved).pools() == {1: ("a", "b"), 3: ("a",)}
    with pytest.raises(UavspecError, match=r"round must be > the last recorded \(3\)"):
        history.record(3, [], [])


def test_bad_files(tmp_path: Path) -> None:
    with pytest.raises(UavspecError, match="does not exist"):
        Archive.load(tmp_path / "none.json")
    (tmp_path / "a.json").write_text("{", encoding="utf-8")
    with pytest.raises(UavspecError, match="not valid JSON"):
        Archive.load(tmp_path / "a.json")
    (tmp_path / "b.json").write_text('{"format": 2, "entries": []}', encoding="utf-8")
    with pytest.raises(UavspecError, match="format must be 1, but got format=2"):
        Archive.load(tmp_path / "b.json")
    (tmp_path / "c.json").write_text('{"format": 1, "entries": [{"name": "x"}]}', encoding="utf-8")
    with pytest.raises(UavspecError, match="ArchiveEntry fields"):
        Archive.load(tmp_path / "c.json")


def test_save_is_atomic(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = synthetic_archive().save(tmp_path / ARCHIVE_FILE)
    before = path.read_bytes()
    bigger = synthetic_archive()
    bigger.add(entry("g", 9, 0.1, 0.1))

    def fail(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        bigger.save(path)
    assert path.read_bytes() == before  # the old file, whole
    assert sorted(p.name for p in tmp_path.iterdir()) == [ARCHIVE_FILE]  # no temp file left
    monkeypatch.undo()
    bigger.save(path)
    assert Archive.load(path) == bigger
