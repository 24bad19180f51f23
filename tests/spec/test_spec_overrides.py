"""Dotted-path overrides: selecting by key, index, name and kind; errors; source marks."""

from __future__ import annotations

from typing import Any

import pytest

from uavspec.errors import Problem, SpecError
from uavspec.spec._overrides import apply_overrides, apply_overrides_with_sources
from uavspec.spec._yaml import Mark, Source, SourceMap, parse_text

TEXT = """\
scenario:
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
sensors:
  - kind: time_fraction
  - kind: time_fraction
    name: clock
rewards:
  terms:
    - {kind: time_penalty, weight: 0.01}
"""


def _apply(overrides: dict[str, Any]) -> tuple[dict[str, Any], SourceMap]:
    data, sources = parse_text(TEXT, "f.yaml")
    return apply_overrides_with_sources(data, sources, overrides, origin="--set")


def test_select_by_key_index_name_and_kind() -> None:
    data, _ = _apply(
        {
            "scenario.agents.uav.dynamics.mass": 2.0,
            "scenario.agents.0.name": "hawk",
            "sensors.clock.stack": 3,
            "sensors.-2.noise_std": 0.5,
            "rewards.terms.time_penalty.weight": 1.5,
        }
    )
    assert data["scenario"]["agents"] == [
        {"name": "hawk", "dynamics": {"kind": "point_mass", "mass": 2.0}}
    ]
    assert data["sensors"] == [
        {"kind": "time_fraction", "noise_std": 0.5},
        {"kind": "time_fraction", "name": "clock", "stack": 3},
    ]
    assert data["rewards"]["terms"] == [{"kind": "time_penalty", "weight": 1.5}]


def test_whole_values_and_declared_sections_can_be_set() -> None:
    data, sources = _apply(
        {"scenario.obstacles.count": 8, "rewards.terms.0": {"kind": "time_penalty"}}
    )
    assert data["scenario"]["obstacles"] == {"count": 8}
    assert data["rewards"]["terms"] == [{"kind": "time_penalty"}]
    at = Source(Mark("--set", 1, 0), Mark("--set", 1, 0))
    assert sources[("scenario", "obstacles")] == at
    assert sources[("scenario", "obstacles", "count")] == at
    assert sources[("rewards", "terms", 0, "kind")] == Source(
        Mark("--set", 2, 0), Mark("--set", 2, 0)
    )
    assert ("rewards", "terms", 0, "weight") not in sources


def test_input_is_not_modified() -> None:
    data, sources = parse_text(TEXT, "f.yaml")
    before = repr(data), len(sources)
    apply_overrides_with_sources(data, sources, {"sensors.0.stack": 2})
    assert (repr(data), len(sources)) == before


def test_plain_form_without_a_source_map() -> None:
    data, _ = parse_text(TEXT, "f.yaml")
    new = apply_overrides(data, {"sensors.clock.stack": 2})
    assert new["sensors"][1] == {"kind": "time_fraction", "name": "clock", "stack": 2}
    with pytest.raises(SpecError) as caught:
        apply_overrides(data, {"sensors.clok": 1}, origin="stage 'hover'")
    assert [str(p) for p in caught.value.problems] == [
        "stage 'hover':1:0: sensors.clok: no entry 'clok' in 'sensors'; did you mean 'clock'?"
        " (entries: time_fraction, clock; or use an index)"
    ]


@pytest.mark.parametrize(
    ("path", "message"),
    [
        ("scenario.agentz.0.name", "no key 'agentz' in 'scenario'; did you mean 'agents'?"),
        ("scenaro.agents", "no key 'scenaro' at the top level; did you mean 'scenario'?"),
        ("sensors.clok.stack", "no entry 'clok' in 'sensors'; did you mean 'clock'?"),
        ("sensors.time_fraction.stack", "2 entries in 'sensors' have kind 'time_fraction'"),
        ("sensors.5.stack", "index 5 is out of range in 'sensors' (2 items)"),
        ("rewards.terms.0.weight.x", "'rewards.terms.0.weight' is 0.01, which has no key 'x'"),
        ("scenario..agents", "empty segment in the path 'scenario..agents'"),
    ],
)
def test_paths_that_do_not_exist(path: str, message: str) -> None:
    with pytest.raises(SpecError) as caught:
        _apply({"sensors.0.stack": 2, path: 1})
    (problem,) = caught.value.problems
    assert (problem.file, problem.line, problem.column, problem.key) == ("--set", 2, 0, path)
    assert problem.message.startswith(message)


def test_every_bad_path_is_reported() -> None:
    with pytest.raises(SpecError) as caught:
        _apply({"a.b": 1, "sensors.9": 2})
    assert [(p.line, p.key) for p in caught.value.problems] == [(1, "a.b"), (2, "sensors.9")]


def test_new_key_in_an_existing_mapping_is_allowed() -> None:
    data, _ = _apply({"scenario.agents.uav.dynamics.massx": 3})
    assert data["scenario"]["agents"][0]["dynamics"] == {
        "kind": "point_mass",
        "mass": 1.0,
        "massx": 3,
    }


def test_marks_from_a_file_are_kept_for_the_value() -> None:
    data, sources = parse_text(TEXT, "f.yaml")
    over, over_sources = parse_text("sensors.clock:\n  kind: time_fraction\n  stack: 4\n", "o")
    marks = {p: over_sources[p] for p in over_sources if p}
    data, sources = apply_overrides_with_sources(data, sources, over, override_sources=marks)
    assert data["sensors"][1] == {"kind": "time_fraction", "stack": 4}
    assert sources[("sensors", 1)].key == Mark("o", 1, 1)
    assert sources[("sensors", 1, "stack")] == Source(Mark("o", 3, 3), Mark("o", 3, 10))
    assert sources.problem(("sensors", 1, "stack"), "m") == Problem(
        "o", 3, 3, "sensors.1.stack", "m"
    )
