"""Dotted-path overrides: ``{"scenario.obstacles.count": 8}`` sets one value in spec data.

A segment is a mapping key, an integer index into a list, or, in a list of mappings, the
entry whose ``name`` (failing that, whose ``kind``) equals it::

    rewards.terms.approach_target.weight: 2.0
    sensors.0.max_length: 30

The last segment may add a new key to an existing mapping (the spec model then says whether
it is known); a missing section the model declares (``scenario.obstacles``) is created. Any
other path that does not exist is an error with a did-you-mean.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from uavspec.errors import Problem, SpecError, did_you_mean
from uavspec.spec._modelpath import child, field_names, is_model, type_at, unwrap
from uavspec.spec._problems import show
from uavspec.spec._yaml import KeyPath, Mark, Source, SourceMap, dotted
from uavspec.spec.models import Spec


class _PathError(Exception):
    """An override path that does not lead anywhere; the message says why."""


def _where(path: KeyPath) -> str:
    return f"in {dotted(path)!r}" if path else "at the top level"


def _select(items: list[Any], segment: str, path: KeyPath) -> int:
    """The index of the list entry that ``segment`` names (an index, a name or a kind)."""
    if segment.lstrip("-").isdigit():
        index = int(segment)
        if not -len(items) <= index < len(items):
            raise _PathError(f"index {index} is out of range {_where(path)} ({len(items)} items)")
        return index % len(items)
    for key in ("name", "kind"):
        hits = [
            i for i, item in enumerate(items) if isinstance(item, dict) and item.get(key) == segment
        ]
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise _PathError(
                f"{len(hits)} entries {_where(path)} have {key} {segment!r}; select one by index"
                + (" or name" if key == "kind" else "")
            )
    labels = [str(item.get("name") or item.get("kind")) for item in items if isinstance(item, dict)]
    raise _PathError(
        f"no entry {segment!r} {_where(path)}{did_you_mean(segment, labels)}"
        f" (entries: {', '.join(labels) if labels else 'none'}; or use an index)"
    )


def _makes_mapping(t: Any) -> bool:
    bare = unwrap(t)[0]
    return is_model(bare) or getattr(bare, "__origin__", None) is dict


def target_path(data: dict[str, Any], dotted_path: str) -> tuple[KeyPath, list[KeyPath]]:
    """Resolve ``dotted_path`` in ``data`` (creating declared sections on the way).

    Returns the data key path of the value to set and the paths of the sections created.
    Raises ``_PathError`` when the path does not exist.
    """
    segments = dotted_path.split(".")
    if not all(segments):
        raise _PathError(f"empty segment in the path {dotted_path!r}")
    node: Any = data
    path: KeyPath = ()
    created: list[KeyPath] = []
    for depth, segment in enumerate(segments):
        last = depth == len(segments) - 1
        if isinstance(node, list):
            index = _select(node, segment, path)
            path, node = (*path, index), node[index]
        elif isinstance(node, dict):
            if segment not in node and not last:
                declared = type_at(Spec, path, data)
                if not _makes_mapping(child(declared, segment)):
                    candidates = sorted(set(node) | set(field_names(declared)))
                    raise _PathError(
                        f"no key {segment!r} {_where(path)}{did_you_mean(segment, candidates)}"
                    )
                node[segment] = {}
                created.append((*path, segment))
            path = (*path, segment)
            node = node.get(segment)
        else:
            raise _PathError(f"{dotted(path)!r} is {show(node)}, which has no key {segment!r}")
    return path, created


def _set(data: dict[str, Any], path: KeyPath, value: Any) -> None:
    node: Any = data
    for segment in path[:-1]:
        node = node[segment]
    node[path[-1]] = value


def _value_sources(value: Any, source: Source, rel: KeyPath = ()) -> dict[KeyPath, Source]:
    """Every key path inside ``value``, all at ``source`` (for values without their own marks)."""
    entries = {rel: source}
    items = (
        value.items()
        if isinstance(value, dict)
        else enumerate(value)
        if isinstance(value, list)
        else []
    )
    for key, item in items:
        entries.update(_value_sources(item, source, (*rel, key)))
    return entries


def apply_overrides_with_sources(
    data: dict[str, Any],
    sources: SourceMap,
    overrides: Mapping[str, Any],
    *,
    origin: str = "<overrides>",
    override_sources: Mapping[KeyPath, Source] | None = None,
) -> tuple[dict[str, Any], SourceMap]:
    """Apply ``overrides`` (dotted path -> value, in order) to a copy of ``data`` and its map.

    ``override_sources`` gives the marks of the overrides as written in a file, keyed by
    ``(dotted path, *path inside the value)``, e.g. ``sources.subtree(("curriculum",
    "stages", 0, "overrides"))``; without it an override is shown as ``origin:n:0``, ``n``
    its 1-based position. An overridden value's key paths point at the override. Raises
    :class:`SpecError` listing every path that does not exist.
    """
    data, sources = copy.deepcopy(data), sources.copy()
    marks = override_sources or {}
    problems: list[Problem] = []
    for n, (key, value) in enumerate(overrides.items(), start=1):
        default = Mark(origin, n, 0)
        here = marks.get((key,), Source(default, default))
        try:
            path, created = target_path(data, key)
        except _PathError as error:
            problems.append(Problem(here.key.file, here.key.line, here.key.column, key, str(error)))
            continue
        _set(data, path, copy.deepcopy(value))
        for section in created:
            sources.replace_subtree(section, {(): here})
        rel = {p[1:]: s for p, s in marks.items() if p[:1] == (key,) and len(p) > 1}
        sources.replace_subtree(path, {**_value_sources(value, here), **rel, (): here})
    if problems:
        raise SpecError(problems)
    return data, sources


def apply_overrides(
    data: dict[str, Any], overrides: Mapping[str, Any], *, origin: str = "<overrides>"
) -> dict[str, Any]:
    """:func:`apply_overrides_with_sources` for data without a source map: the new data.

    ``data`` holds lists, not tuples (``model_dump(mode="json")``, or loaded YAML).
    """
    return apply_overrides_with_sources(data, SourceMap(), overrides, origin=origin)[0]
