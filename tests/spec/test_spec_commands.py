"""The ``validate`` and ``schema`` commands."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from uavspec.cli import main
from uavspec.commands._options import parse_overrides
from uavspec.errors import SpecError

TINY = Path(__file__).parent / "valid" / "tiny.yaml"


def test_validate_prints_a_summary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(TINY), "--set", "termination.max_steps=42"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert "tiny" in out
    assert out.strip().splitlines()[-1] == f"{TINY}: ok"


def test_validate_reports_set_problems_at_their_position(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code = main(["validate", str(TINY), "--set", "seed=3", "--set", "termination.max_steps=0"])
    _, err = capsys.readouterr()
    assert (code, err) == (2, "--set:2:0: termination.max_steps: must be >= 1, got 0\n")


def test_set_values_are_yaml_and_bad_ones_are_all_reported() -> None:
    assert parse_overrides(["a=1", "b=[x, 2.5]", "c={k: true}", "d=", "e=hello world"]) == {
        "a": 1,
        "b": ["x", 2.5],
        "c": {"k": True},
        "d": None,
        "e": "hello world",
    }
    with pytest.raises(SpecError) as caught:
        parse_overrides(["ok=1", "novalue", "t=!!python/name:os.system", "f=[1"])
    assert [(p.line, p.key) for p in caught.value.problems] == [(2, ""), (3, "t"), (4, "f")]
    assert caught.value.problems[0].message == "expected PATH=VALUE, got 'novalue'"


def test_validate_prints_the_env_summary_and_full_layout(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["validate", str(TINY), "--layout"]) == 0
    out, _ = capsys.readouterr()
    assert "agent 'uav': point_mass dynamics" in out
    assert "observation: Box((1,)) float32" in out
    assert "time_fraction.fraction" in out
    assert out.endswith(f"{TINY}: ok\n")


def test_schema_is_json_with_dialect_title_and_loader_keys(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["schema"]) == 0
    printed, _ = capsys.readouterr()
    schema = json.loads(printed)
    assert list(schema)[:2] == ["$schema", "title"]
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["title"].startswith("uavspec experiment spec")
    assert schema["additionalProperties"] is False
    assert {"name", "scenario", "sensors", "rewards", "extends", "overrides"} <= set(
        schema["properties"]
    )
    assert set(schema["required"]) == {"name", "scenario"}  # sensors, rewards: or per agent
    out = tmp_path / "editor" / "uavspec.schema.json"
    assert main(["schema", "--out", str(out)]) == 0
    assert out.read_text() == printed


def test_schema_help_explains_the_language_server_comment(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        main(["schema", "--help"])
    assert "# yaml-language-server: $schema=" in capsys.readouterr().out
