"""Load a spec file: safe YAML with line marks, ``extends``, ``overrides``, validation.

>>> spec = load_spec("specs/quickstart.yaml", {"scenario.obstacles.count": 8})

Steps, each keeping a :class:`SourceMap` (key path -> file, line, column):

1. read the file safely (no tag builds a Python object; duplicate keys are errors);
2. merge it over the files it ``extends`` (recursively), then apply its ``overrides:``;
3. apply the ``overrides`` argument (dotted path -> value);
4. validate with :class:`~uavspec.spec.models.Spec`, then run the cross-field checks.

Every problem with the input, at any step, is raised as one :class:`~uavspec.errors.SpecError`
listing every :class:`~uavspec.errors.Problem` found (``file:line:column: key.path: message``),
sorted by file and line. The returned :class:`Spec` carries no source information; use
:func:`load_spec_with_source` to get it too (for example to apply curriculum overrides later
with :func:`apply_overrides_with_sources` and validate again with :func:`validate_data`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from uavspec.errors import Problem, SpecError
from uavspec.spec._checks import cross_checks
from uavspec.spec._extends import deep_merge, resolve_file
from uavspec.spec._overrides import apply_overrides, apply_overrides_with_sources
from uavspec.spec._problems import problems_from
from uavspec.spec._yaml import KeyPath, Mark, Source, SourceMap, dotted, parse_text
from uavspec.spec.models import Spec

__all__ = [
    "KeyPath",
    "Mark",
    "Source",
    "SourceInfo",
    "SourceMap",
    "apply_overrides",
    "apply_overrides_with_sources",
    "deep_merge",
    "dotted",
    "load_spec",
    "load_spec_data",
    "load_spec_with_source",
    "parse_assignment",
    "parse_text",
    "validate_data",
]


@dataclass(frozen=True)
class SourceInfo:
    """Where a loaded spec came from.

    ``file`` is the spec file as it was named, ``files`` it and every base it extends (in the
    order read), ``data`` the resolved mapping that was validated and ``sources`` its map.
    """

    file: str
    files: tuple[str, ...]
    data: dict[str, Any]
    sources: SourceMap


def _sorted(problems: list[Problem]) -> list[Problem]:
    """``problems`` sorted by place, each once (a stage's checks meet the base's problems)."""
    unique = dict.fromkeys(problems)
    return sorted(unique, key=lambda p: (p.file, p.line, p.column, p.key))


def load_spec_data(
    path: str | Path,
    overrides: Mapping[str, Any] | None = None,
    *,
    overrides_origin: str = "<overrides>",
) -> tuple[dict[str, Any], SourceMap]:
    """The resolved spec data (extends merged, overrides applied) and its source map.

    ``overrides`` are applied last, in order; a problem with one is shown at
    ``overrides_origin:n:0`` (``n`` its 1-based position).
    """
    data, sources, _ = _resolve(path, overrides, overrides_origin)
    return data, sources


def _resolve(
    path: str | Path, overrides: Mapping[str, Any] | None, origin: str
) -> tuple[dict[str, Any], SourceMap, list[str]]:
    data, sources, files = resolve_file(Path(path), str(path))
    if overrides:
        data, sources = apply_overrides_with_sources(data, sources, overrides, origin=origin)
    return data, sources, files


def validate_data(
    data: dict[str, Any], sources: SourceMap, *, several_agents: bool = False
) -> Spec:
    """Validate resolved data as a :class:`Spec` and run the cross-field checks.

    Raises :class:`SpecError` with every problem, each located through ``sources``. Several
    agents, teams and outcomes are refused unless ``several_agents`` (the multi-agent game).
    """
    try:
        spec = Spec.model_validate(data)
    except ValidationError as error:
        raise SpecError(_sorted(problems_from(error, Spec, data, sources))) from None
    problems = cross_checks(spec, data, sources, several_agents=several_agents)
    if problems:
        raise SpecError(_sorted(problems))
    return spec


def load_spec_with_source(
    path: str | Path,
    overrides: Mapping[str, Any] | None = None,
    *,
    overrides_origin: str = "<overrides>",
    several_agents: bool = False,
) -> tuple[Spec, SourceInfo]:
    """Load, resolve and validate a spec file; also say where every value came from."""
    data, sources, files = _resolve(path, overrides, overrides_origin)
    spec = validate_data(data, sources, several_agents=several_agents)
    return spec, SourceInfo(str(path), tuple(files), data, sources)


def load_spec(
    path: str | Path, overrides: Mapping[str, Any] | None = None, *, several_agents: bool = False
) -> Spec:
    """Load, resolve and validate a spec file (see the module docstring for the steps).

    ``overrides`` maps dotted paths to values, e.g. ``{"rewards.terms.time_penalty.weight": 2}``.
    ``several_agents`` accepts several agents, teams and ``outcomes`` (for the multi-agent
    game, :class:`uavspec.envs.game.BatchedGame`); by default they are refused.
    Raises :class:`SpecError` for any problem with the file or the overrides.
    """
    return load_spec_with_source(path, overrides, several_agents=several_agents)[0]


def parse_assignment(text: str, origin: str = "--set", index: int = 1) -> tuple[str, Any]:
    """``"a.b=value"`` -> ``("a.b", value)`` with the value parsed as a YAML flow value.

    A problem is shown at ``origin:index:column``.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        message = f"expected PATH=VALUE, got {text!r}"
        raise SpecError([Problem(origin, index, 0, key if sep else "", message)])
    try:
        value, _ = parse_text(raw, origin)
    except SpecError as error:
        found = [
            Problem(origin, index, len(key) + 1 + p.column, key, p.message) for p in error.problems
        ]
        raise SpecError(found) from None
    return key, value
