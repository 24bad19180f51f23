"""Every broken spec in ``broken/`` fails ``uavspec validate`` with exit 2, no traceback, and a
problem at the key and line its header names.

Header of a broken file (comments at the top)::

    # expect: KEY:LINE [| KEY:LINE ...]   one of these (an empty KEY: the problem has no key)
    # expect-file: bases/x.yaml           the file the problem is in (default: this file)
    # expect-message: some text           text the problem's message contains
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import pytest

from uavspec.cli import main

HERE = Path(__file__).parent
BROKEN = sorted((HERE / "broken").glob("*.yaml"))
VALID = sorted((HERE / "valid").glob("*.yaml"))


@dataclass(frozen=True)
class Expectation:
    places: tuple[tuple[str, int], ...]  # (key, line) alternatives
    file: str
    message: str


def read_expectation(path: Path) -> Expectation:
    places: tuple[tuple[str, int], ...] = ()
    file, message = str(path), ""
    for line in path.read_text().splitlines():
        if not line.startswith("#"):
            break
        tag, _, value = line[1:].strip().partition(":")
        value = value.strip()
        if tag == "expect":
            pairs = [alt.strip().rsplit(":", 1) for alt in value.split("|")]
            places = tuple((key, int(number)) for key, number in pairs)
        elif tag == "expect-file":
            file = os.path.normpath(os.path.join(os.path.dirname(str(path)), value))
        elif tag == "expect-message":
            message = value
    assert places, f"{path.name} has no '# expect: KEY:LINE' header"
    return Expectation(places, file, message)


def _matches(problem_line: str, expect: Expectation, key: str, line: int) -> bool:
    head = f"{expect.file}:{line}:"
    if not problem_line.startswith(head):
        return False
    rest = problem_line[len(head) :].split(": ", 1)[1]  # after the column
    if key:
        if not rest.startswith(f"{key}: "):
            return False
        rest = rest[len(key) + 2 :]
    return expect.message in rest


def test_corpus_is_large_enough() -> None:
    assert len(BROKEN) >= 20


@pytest.mark.parametrize("path", BROKEN, ids=[p.stem for p in BROKEN])
def test_broken_spec_is_reported(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    expect = read_expectation(path)
    code = main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert code == 2
    assert "Traceback" not in out + err
    lines = err.strip().splitlines()
    assert lines, "no problem printed"
    found = [
        (key, line) for key, line in expect.places for p in lines if _matches(p, expect, key, line)
    ]
    assert found, f"expected one of {expect.places} in {expect.file}, got:\n{err}"


@pytest.mark.parametrize("path", VALID, ids=[p.stem for p in VALID])
def test_valid_spec_passes(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert (code, err) == (0, "")
    assert out.strip().endswith(f"{path}: ok")


def test_header_parser_reads_alternatives_and_file(tmp_path: Path) -> None:
    spec = tmp_path / "x.yaml"
    spec.write_text(
        "# about\n# expect: a.b:3 | :4\n# expect-file: bases/y.yaml\n# expect-message: m\nk: 1\n"
    )
    expect = read_expectation(spec)
    assert expect == Expectation((("a.b", 3), ("", 4)), str(tmp_path / "bases" / "y.yaml"), "m")
