"""Safe, line-aware YAML reading: data, the source map of every key path, and its errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from uavspec.errors import Problem, SpecError
from uavspec.spec._yaml import Mark, Source, SourceMap, dotted, parse_text, read_mapping

TEXT = """\
name: demo
scenario:
  agents:
    - name: uav
      spawn: {kind: fixed, position: [0, 0, 2]}
sensors:
  - kind: time_fraction
"""


def _lines(sources: SourceMap) -> dict[str, tuple[int, int, int, int]]:
    return {
        dotted(p): (s.key.line, s.key.column, s.value.line, s.value.column)
        for p, s in ((p, sources[p]) for p in sources)
    }


def test_source_map_has_every_key_and_item_with_1_based_marks() -> None:
    data, sources = parse_text(TEXT, "f.yaml")
    assert data == {
        "name": "demo",
        "scenario": {
            "agents": [{"name": "uav", "spawn": {"kind": "fixed", "position": [0, 0, 2]}}]
        },
        "sensors": [{"kind": "time_fraction"}],
    }
    assert _lines(sources) == {
        "": (1, 1, 1, 1),
        "name": (1, 1, 1, 7),
        "scenario": (2, 1, 3, 3),
        "scenario.agents": (3, 3, 4, 5),
        "scenario.agents.0": (4, 7, 4, 7),
        "scenario.agents.0.name": (4, 7, 4, 13),
        "scenario.agents.0.spawn": (5, 7, 5, 14),
        "scenario.agents.0.spawn.kind": (5, 15, 5, 21),
        "scenario.agents.0.spawn.position": (5, 28, 5, 38),
        "scenario.agents.0.spawn.position.0": (5, 39, 5, 39),
        "scenario.agents.0.spawn.position.1": (5, 42, 5, 42),
        "scenario.agents.0.spawn.position.2": (5, 45, 5, 45),
        "sensors": (6, 1, 7, 3),
        "sensors.0": (7, 5, 7, 5),
        "sensors.0.kind": (7, 5, 7, 11),
    }
    assert all(sources[p].key.file == "f.yaml" for p in sources)


def test_locate_falls_back_to_the_nearest_written_ancestor() -> None:
    _, sources = parse_text(TEXT, "f.yaml")
    found, source = sources.locate(("scenario", "agents", 0, "dynamics", "mass"))
    assert found == ("scenario", "agents", 0)
    assert source == Source(Mark("f.yaml", 4, 7), Mark("f.yaml", 4, 7))
    problem = sources.problem(("scenario", "agents", 0, "dynamics"), "missing")
    assert problem == Problem("f.yaml", 4, 7, "scenario.agents.0.dynamics", "missing")


def test_problem_at_value_only_when_the_value_is_on_the_key_line() -> None:
    _, sources = parse_text(TEXT, "f.yaml")
    assert sources.problem(("name",), "m", at_value=True) == Problem("f.yaml", 1, 7, "name", "m")
    # a block value below its key is shown at the key
    assert sources.problem(("scenario",), "m", at_value=True) == Problem(
        "f.yaml", 2, 1, "scenario", "m"
    )


def test_duplicate_keys_name_both_lines() -> None:
    with pytest.raises(SpecError) as caught:
        parse_text("a: 1\nb:\n  c: 1\n  c: 2\na: 3\n", "f.yaml")
    assert caught.value.problems == [
        Problem("f.yaml", 4, 3, "b.c", "duplicate key 'c' (first defined on line 3)"),
        Problem("f.yaml", 5, 1, "a", "duplicate key 'a' (first defined on line 1)"),
    ]


@pytest.mark.parametrize(
    ("text", "tag", "column"),
    [
        ("a: !!python/object/apply:os.system [ls]\n", "!!python/object/apply:os.system", 4),
        ("a: !!python/name:os.system\n", "!!python/name:os.system", 4),
        ("a: !custom 1\n", "!custom", 4),
        ("a: !!binary aGk=\n", "!!binary", 4),
        ("a: !!set {x}\n", "!!set", 4),
    ],
)
def test_non_plain_tags_are_errors_with_their_line(text: str, tag: str, column: int) -> None:
    with pytest.raises(SpecError) as caught:
        parse_text(text, "f.yaml")
    assert caught.value.problems == [
        Problem("f.yaml", 1, column, "", f"tag {tag!r} is not allowed; use plain YAML values")
    ]


def test_plain_values_keys_as_text_timestamps_as_strings() -> None:
    data, _ = parse_text("1: x\ntrue: y\nd: 2001-12-14\ns: !!str 5\nf: .inf\nn: null\n", "f")
    assert data == {
        "1": "x",
        "true": "y",
        "d": "2001-12-14",
        "s": "5",
        "f": float("inf"),
        "n": None,
    }


def test_merge_keys_and_aliases() -> None:
    data, sources = parse_text("b: &b {x: 1, y: 2}\nc:\n  <<: *b\n  y: 3\n", "f")
    assert data == {"b": {"x": 1, "y": 2}, "c": {"x": 1, "y": 3}}
    assert (sources[("c", "y")].key.line, sources[("c", "x")].key.line) == (4, 1)


@pytest.mark.parametrize(
    ("text", "line", "column", "message"),
    [
        (
            "a: {b: 1\nc: 2\n",
            2,
            2,
            "expected ',' or '}', but got ':'"
            " (while parsing a flow mapping that started on line 1, column 4)",
        ),
        (
            "a: 1\nb: [1, 2\n" + "".join(f"k{i}: {i}\n" for i in range(8)),
            3,
            3,
            "expected ',' or ']', but got ':'"
            " (while parsing a flow sequence that started on line 2, column 4)",
        ),
        (
            'a: "abc\nb: 2\n',
            3,
            1,
            "found unexpected end of stream"
            " (while scanning a quoted scalar that started on line 1, column 4)",
        ),
        ("a:\n\tb: 1\n", 2, 1, "found character '\\t' that cannot start any token"),
        ("a: *nope\n", 1, 4, "found undefined alias 'nope'"),
        ("a: &x [1, *x]\n", 1, 4, "recursive alias"),
        ("--- 1\n--- 2\n", 2, 1, "but found another document"),
        ("? [a, b]\n: 1\n", 1, 3, "mapping keys must be plain strings"),
    ],
)
def test_malformed_yaml_gives_file_line_column(
    text: str, line: int, column: int, message: str
) -> None:
    with pytest.raises(SpecError) as caught:
        parse_text(text, "f.yaml")
    (problem,) = caught.value.problems
    assert (problem.file, problem.line, problem.column) == ("f.yaml", line, column)
    assert problem.message.startswith(message)


def test_read_mapping_file_errors(tmp_path: Path) -> None:
    cases = {"missing.yaml": None, "list.yaml": "- 1\n", "empty.yaml": "# nothing\n"}
    for name, text in cases.items():
        if text is not None:
            (tmp_path / name).write_text(text)
    found = {}
    for name in cases:
        with pytest.raises(SpecError) as caught:
            read_mapping(tmp_path / name, name)
        found[name] = [str(p) for p in caught.value.problems]
    assert found == {
        "missing.yaml": ["missing.yaml:0:0: file not found"],
        "list.yaml": ["list.yaml:1:1: the top level must be a mapping of keys, but it is a list"],
        "empty.yaml": ["empty.yaml:1:1: the top level must be a mapping of keys, but it is empty"],
    }


def test_replace_subtree_drops_old_entries() -> None:
    m = Mark("f", 1, 1)
    n = Mark("g", 9, 9)
    sources = SourceMap({(): Source(m, m), ("a",): Source(m, m), ("a", "b"): Source(m, m)})
    sources.replace_subtree(("a",), {(): Source(n, n), ("c",): Source(n, n)})
    assert dict((p, sources[p]) for p in sources) == {
        (): Source(m, m),
        ("a",): Source(n, n),
        ("a", "c"): Source(n, n),
    }
