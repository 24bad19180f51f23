"""``extends``: deep merge with source marks, lists of bases, cycles and missing bases."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from uavspec.errors import SpecError
from uavspec.spec._extends import deep_merge, resolve_file
from uavspec.spec._yaml import Mark, Source, SourceMap, parse_text


def _src(text: str, file: str) -> tuple[dict[str, Any], SourceMap]:
    data, sources = parse_text(text, file)
    return data, sources


def test_deep_merge_merges_mappings_and_replaces_everything_else() -> None:
    base, base_sources = _src("a: {x: 1, y: [1, 2], z: {p: 1}}\nb: 2\nc: [1, 2, 3]\n", "base")
    top, top_sources = _src("a: {y: [9], z: 5}\nc: [7]\nd: new\n", "top")
    merged = deep_merge(base, base_sources, top, top_sources)
    assert merged == {"a": {"x": 1, "y": [9], "z": 5}, "b": 2, "c": [7], "d": "new"}
    files = {p: (base_sources[p].key.file, base_sources[p].key.line) for p in base_sources}
    assert files == {
        (): ("base", 1),
        ("a",): ("top", 1),
        ("a", "x"): ("base", 1),
        ("a", "y"): ("top", 1),
        ("a", "y", 0): ("top", 1),
        ("a", "z"): ("top", 1),
        ("b",): ("base", 2),
        ("c",): ("top", 2),
        ("c", 0): ("top", 2),
        ("d",): ("top", 3),
    }
    assert base == {"a": {"x": 1, "y": [1, 2], "z": {"p": 1}}, "b": 2, "c": [1, 2, 3]}


def _write(folder: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)


def test_list_of_bases_applies_in_order_then_the_child(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "bases/one.yaml": "a: 1\nb: 1\nc: {x: 1}\n",
            "bases/two.yaml": "extends: deeper/three.yaml\nb: 2\nc: {y: 2}\n",
            "bases/deeper/three.yaml": "d: 3\n",
            "child.yaml": "extends: [bases/one.yaml, bases/two.yaml]\nc: {z: 3}\n",
        },
    )
    file = str(tmp_path / "child.yaml")
    data, sources, files = resolve_file(tmp_path / "child.yaml", file)
    assert data == {"a": 1, "b": 2, "c": {"x": 1, "y": 2, "z": 3}, "d": 3}
    one, two = str(tmp_path / "bases/one.yaml"), str(tmp_path / "bases/two.yaml")
    three = str(tmp_path / "bases/deeper/three.yaml")
    assert files == [file, one, two, three]
    assert sources[("a",)].key == Mark(one, 1, 1)
    assert sources[("b",)].key == Mark(two, 2, 1)
    assert sources[("c", "x")].key.file == one
    assert sources[("c", "z")].key == Mark(file, 2, 5)
    assert sources[("d",)].key == Mark(three, 1, 1)
    assert "extends" not in data


def test_own_overrides_apply_after_the_merge_and_keep_their_lines(tmp_path: Path) -> None:
    _write(
        tmp_path,
        {
            "base.yaml": "a: {b: 1}\noverrides:\n  a.b: 2\n",
            "child.yaml": "extends: base.yaml\na: {c: 1}\noverrides:\n  a.c: 5\n",
        },
    )
    data, sources, _ = resolve_file(tmp_path / "child.yaml", "child.yaml")
    assert data == {"a": {"b": 2, "c": 5}}
    assert sources[("a", "b")] == Source(Mark("base.yaml", 3, 3), Mark("base.yaml", 3, 8))
    assert sources[("a", "c")] == Source(Mark("child.yaml", 4, 3), Mark("child.yaml", 4, 8))


def test_cycle_lists_every_file(tmp_path: Path) -> None:
    _write(tmp_path, {"a.yaml": "extends: b.yaml\n", "b.yaml": "x: 1\nextends: a.yaml\n"})
    with pytest.raises(SpecError) as caught:
        resolve_file(tmp_path / "a.yaml", "a.yaml")
    assert [str(p) for p in caught.value.problems] == [
        "b.yaml:2:10: extends: cyclic extends: a.yaml -> b.yaml -> a.yaml"
    ]


def test_self_extension_is_a_cycle(tmp_path: Path) -> None:
    _write(tmp_path, {"a.yaml": "extends: [a.yaml]\n"})
    with pytest.raises(SpecError) as caught:
        resolve_file(tmp_path / "a.yaml", "a.yaml")
    assert [str(p) for p in caught.value.problems] == [
        "a.yaml:1:11: extends.0: cyclic extends: a.yaml -> a.yaml"
    ]


def test_missing_base_is_reported_at_the_extends_line(tmp_path: Path) -> None:
    _write(tmp_path, {"sub/a.yaml": "x: 1\nextends: ../nope.yaml\n"})
    with pytest.raises(SpecError) as caught:
        resolve_file(tmp_path / "sub/a.yaml", "sub/a.yaml")
    assert [str(p) for p in caught.value.problems] == [
        "sub/a.yaml:2:10: extends: base spec '../nope.yaml' not found (looked for nope.yaml)"
    ]


def test_overrides_must_be_a_mapping(tmp_path: Path) -> None:
    _write(tmp_path, {"a.yaml": "x: 1\noverrides: [x, 2]\n"})
    with pytest.raises(SpecError) as caught:
        resolve_file(tmp_path / "a.yaml", "a.yaml")
    assert [str(p) for p in caught.value.problems] == [
        "a.yaml:2:12: overrides: overrides must be a mapping of dotted paths to values"
    ]
