"""``extends:`` resolution: a spec file deep-merged over the base files it names.

For one file: its bases (``extends: base.yaml`` or a list, paths relative to the file) are
resolved recursively and merged in order, then the file's own keys are merged over them, then
the file's own ``overrides:`` are applied. Mappings merge key by key; anything else (lists,
scalars) replaces. Every value keeps the file and line it came from.
"""

from __future__ import annotations

import copy
import os
from pathlib import Path
from typing import Any

from uavspec.errors import SpecError
from uavspec.spec._overrides import apply_overrides_with_sources
from uavspec.spec._yaml import KeyPath, SourceMap, read_mapping


def deep_merge(
    base: dict[str, Any],
    base_sources: SourceMap,
    top: dict[str, Any],
    top_sources: SourceMap,
    path: KeyPath = (),
) -> dict[str, Any]:
    """``top`` merged over ``base``: mappings recursively, other values replaced.

    ``base_sources`` is updated in place to describe the result (entries of replaced values
    are dropped, ``top``'s are copied in). Neither data argument is modified.
    """
    result = dict(base)
    for key, value in top.items():
        here = (*path, key)
        if isinstance(value, dict) and isinstance(result.get(key), dict):
            top_source = top_sources.get(here)
            if top_source is not None:
                base_sources[here] = top_source
            result[key] = deep_merge(result[key], base_sources, value, top_sources, here)
        else:
            result[key] = copy.deepcopy(value)
            base_sources.replace_subtree(here, top_sources.subtree(here))
    return result


def _display(child_file: str, base: str) -> str:
    """How a base file is shown: its path relative to where the child was shown."""
    return os.path.normpath(os.path.join(os.path.dirname(child_file), base))


def _base_names(data: dict[str, Any], sources: SourceMap) -> list[tuple[str, KeyPath]]:
    """The ``extends`` entries with their key paths; a type error is a problem."""
    raw = data.get("extends")
    if raw is None:
        return []
    entries: list[tuple[Any, KeyPath]] = [(raw, ("extends",))]
    if isinstance(raw, list):
        entries = [(item, ("extends", i)) for i, item in enumerate(raw)]
    bad = [path for item, path in entries if not isinstance(item, str) or not item]
    if bad:
        message = "extends must be a file name or a list of file names"
        raise SpecError([sources.problem(p, message, at_value=True) for p in bad])
    return [(str(item), path) for item, path in entries]


def resolve_file(
    path: Path, file: str, chain: tuple[tuple[Path, str], ...] = ()
) -> tuple[dict[str, Any], SourceMap, list[str]]:
    """Read ``path`` (shown as ``file``) with its bases merged and its overrides applied.

    Returns the data, its source map and every file read (this one first). ``chain`` holds
    the files that extend this one, to detect cycles.
    """
    data, sources = read_mapping(path, file)
    chain = (*chain, (path.resolve(), file))
    merged: dict[str, Any] = {}
    merged_sources = SourceMap({(): sources[()]})
    files = [file]
    for base, key in _base_names(data, sources):
        base_path, base_file = path.parent / base, _display(file, base)
        if base_path.resolve() in [p for p, _ in chain]:
            start = [p for p, _ in chain].index(base_path.resolve())
            cycle = " -> ".join([*(f for _, f in chain[start:]), base_file])
            raise SpecError([sources.problem(key, f"cyclic extends: {cycle}", at_value=True)])
        if not base_path.is_file():
            message = f"base spec {base!r} not found (looked for {base_file})"
            raise SpecError([sources.problem(key, message, at_value=True)])
        base_data, base_sources, base_files = resolve_file(base_path, base_file, chain)
        merged = deep_merge(merged, merged_sources, base_data, base_sources)
        files += [f for f in base_files if f not in files]
    own = {k: v for k, v in data.items() if k not in ("extends", "overrides")}
    merged = deep_merge(merged, merged_sources, own, sources)
    if "overrides" in data:
        merged, merged_sources = _own_overrides(data["overrides"], merged, merged_sources, sources)
    return merged, merged_sources, files


def _own_overrides(
    overrides: Any, data: dict[str, Any], data_sources: SourceMap, file_sources: SourceMap
) -> tuple[dict[str, Any], SourceMap]:
    if overrides is None:
        return data, data_sources
    if not isinstance(overrides, dict):
        message = "overrides must be a mapping of dotted paths to values"
        raise SpecError([file_sources.problem(("overrides",), message, at_value=True)])
    marks = file_sources.subtree(("overrides",))
    marks.pop((), None)
    return apply_overrides_with_sources(data, data_sources, overrides, override_sources=marks)
