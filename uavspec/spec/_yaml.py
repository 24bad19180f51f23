"""Safe, line-aware YAML loading: plain data plus a map from every key path to its source.

Only plain YAML values are built (mappings, sequences, strings, numbers, booleans, null); any
other tag (``!!python/object``, ``!custom``) is a :class:`~uavspec.errors.SpecError` with its
line. Keys are always strings (the key's text as written). Duplicate keys are errors naming
both lines. Timestamps stay strings (no spec field is a date). Lines and columns are 1-based.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from uavspec.errors import Problem, SpecError

KeyPath = tuple[str | int, ...]
"""A location in spec data: mapping keys (str) and list indexes (int), from the root."""

_TAG = "tag:yaml.org,2002:"
_SCALAR_TAGS = {f"{_TAG}{t}" for t in ("null", "bool", "int", "float", "str", "timestamp")}


def dotted(path: KeyPath) -> str:
    """``("scenario", "agents", 0)`` -> ``"scenario.agents.0"``."""
    return ".".join(str(p) for p in path)


@dataclass(frozen=True)
class Mark:
    """A position in a source: file (as shown to the user), 1-based line and column (0: none)."""

    file: str
    line: int
    column: int


@dataclass(frozen=True)
class Source:
    """Where a key path was written: its key and its value (the same mark for list items)."""

    key: Mark
    value: Mark


class SourceMap:
    """Key path -> :class:`Source`. Lookups fall back to the nearest ancestor that is mapped."""

    def __init__(self, entries: dict[KeyPath, Source] | None = None) -> None:
        self._entries: dict[KeyPath, Source] = dict(entries or {})

    def __getitem__(self, path: KeyPath) -> Source:
        return self._entries[path]

    def __setitem__(self, path: KeyPath, source: Source) -> None:
        self._entries[path] = source

    def __contains__(self, path: object) -> bool:
        return path in self._entries

    def __iter__(self) -> Iterator[KeyPath]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def get(self, path: KeyPath) -> Source | None:
        return self._entries.get(path)

    def copy(self) -> SourceMap:
        return SourceMap(self._entries)

    def locate(self, path: KeyPath) -> tuple[KeyPath, Source | None]:
        """The longest mapped prefix of ``path`` and its source (``None`` if nothing is)."""
        for n in range(len(path), -1, -1):
            if path[:n] in self._entries:
                return path[:n], self._entries[path[:n]]
        return (), None

    def subtree(self, path: KeyPath) -> dict[KeyPath, Source]:
        """Entries at or below ``path``, keyed relative to it."""
        n = len(path)
        return {p[n:]: s for p, s in self._entries.items() if p[:n] == path}

    def replace_subtree(self, path: KeyPath, entries: dict[KeyPath, Source]) -> None:
        """Drop every entry at or below ``path``, then add ``entries`` (relative to ``path``)."""
        n = len(path)
        for p in [p for p in self._entries if p[:n] == path]:
            del self._entries[p]
        for rel, source in entries.items():
            self._entries[path + rel] = source

    def problem(self, path: KeyPath, message: str, *, at_value: bool = False) -> Problem:
        """A :class:`Problem` for ``path``, placed at its key or its nearest mapped ancestor.

        With ``at_value`` it points at the value instead, where the value starts on the key's
        line (a scalar or a flow collection; a block below its key is shown at the key).
        """
        found, source = self.locate(path)
        if source is None:
            return Problem("<spec>", 0, 0, dotted(path), message)
        same_line = (source.value.file, source.value.line) == (source.key.file, source.key.line)
        mark = source.value if at_value and found == path and same_line else source.key
        return Problem(mark.file, mark.line, mark.column, dotted(path), message)


def _mark(file: str, node: Node) -> Mark:
    return Mark(file, node.start_mark.line + 1, node.start_mark.column + 1)


def _tag_problem(file: str, node: Node) -> Problem:
    tag = node.tag.replace(_TAG, "!!", 1) if node.tag.startswith(_TAG) else node.tag
    m = _mark(file, node)
    return Problem(file, m.line, m.column, "", f"tag {tag!r} is not allowed; use plain YAML values")


class _Builder:
    """Turns a composed node tree into plain data, recording marks and collecting problems."""

    def __init__(self, file: str, loader: yaml.SafeLoader) -> None:
        self.file = file
        self.loader = loader
        self.sources: dict[KeyPath, Source] = {}
        self.problems: list[Problem] = []
        self._active: set[int] = set()  # node ids being built: catches recursive aliases

    def build(self, node: Node, path: KeyPath) -> Any:
        if id(node) in self._active:
            m = _mark(self.file, node)
            self.problems.append(
                Problem(self.file, m.line, m.column, dotted(path), "recursive alias")
            )
            return None
        self._active.add(id(node))
        try:
            if isinstance(node, MappingNode):
                return self._mapping(node, path)
            if isinstance(node, SequenceNode):
                return self._sequence(node, path)
            return self._scalar(node)
        finally:
            self._active.discard(id(node))

    def _scalar(self, node: Node) -> Any:
        if node.tag not in _SCALAR_TAGS:
            self.problems.append(_tag_problem(self.file, node))
            return None
        if node.tag == f"{_TAG}timestamp":
            return str(node.value)
        return self.loader.construct_object(node, deep=True)

    def _sequence(self, node: SequenceNode, path: KeyPath) -> list[Any]:
        if node.tag != f"{_TAG}seq":
            self.problems.append(_tag_problem(self.file, node))
        items = []
        for i, child in enumerate(node.value):
            mark = _mark(self.file, child)
            self.sources[(*path, i)] = Source(mark, mark)
            items.append(self.build(child, (*path, i)))
        return items

    def _mapping(self, node: MappingNode, path: KeyPath) -> dict[str, Any]:
        if node.tag != f"{_TAG}map":
            self.problems.append(_tag_problem(self.file, node))
        result: dict[str, Any] = {}
        merged: dict[str, Any] = {}
        seen: dict[str, Mark] = {}
        for key_node, value_node in node.value:
            key_mark = _mark(self.file, key_node)
            if key_node.tag == f"{_TAG}merge":
                merged.update(self._merge_sources(value_node, path))
                continue
            if not isinstance(key_node, ScalarNode):
                message = "mapping keys must be plain strings"
                self.problems.append(
                    Problem(self.file, key_mark.line, key_mark.column, dotted(path), message)
                )
                continue
            key = str(key_node.value)
            if key in seen:
                message = f"duplicate key {key!r} (first defined on line {seen[key].line})"
                self.problems.append(
                    Problem(
                        self.file, key_mark.line, key_mark.column, dotted((*path, key)), message
                    )
                )
                continue
            seen[key] = key_mark
            self.sources[(*path, key)] = Source(key_mark, _mark(self.file, value_node))
            result[key] = self.build(value_node, (*path, key))
        return {**{k: v for k, v in merged.items() if k not in result}, **result}

    def _merge_sources(self, node: Node, path: KeyPath) -> dict[str, Any]:
        """The mappings of a ``<<:`` merge key, earlier ones winning (YAML merge semantics)."""
        nodes = node.value if isinstance(node, SequenceNode) else [node]
        merged: dict[str, Any] = {}
        for source in reversed(nodes):
            if not isinstance(source, MappingNode):
                m = _mark(self.file, source)
                self.problems.append(
                    Problem(self.file, m.line, m.column, dotted(path), "'<<' needs a mapping")
                )
                continue
            merged.update(self._mapping(source, path))
        return merged


def _syntax_problem(file: str, error: yaml.YAMLError) -> Problem:
    """Placed where the parser noticed the error; the message names where the construct that
    is left open (a flow ``[`` or ``{``, a quoted string, ...) started, which is often far above.
    """
    if isinstance(error, yaml.MarkedYAMLError) and error.problem_mark is not None:
        mark = error.problem_mark
        text = error.problem or "invalid YAML"
        start = error.context_mark
        elsewhere = start is not None and (start.line, start.column) != (mark.line, mark.column)
        if error.context and start is not None and elsewhere:
            where = f"line {start.line + 1}, column {start.column + 1}"
            text = f"{text} ({error.context} that started on {where})"
        elif error.context:
            text = f"{text} ({error.context})"
        return Problem(file, mark.line + 1, mark.column + 1, "", text)
    return Problem(file, 0, 0, "", f"invalid YAML: {error}")


def parse_text(text: str, file: str) -> tuple[Any, SourceMap]:
    """Parse one YAML document: plain data and the source map (root path ``()`` included).

    An empty document gives ``None``. Raises :class:`SpecError` for malformed YAML,
    forbidden tags and duplicate keys.
    """
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
    except yaml.YAMLError as error:
        raise SpecError([_syntax_problem(file, error)]) from None
    finally:
        loader.dispose()
    if node is None:
        return None, SourceMap({(): Source(Mark(file, 1, 1), Mark(file, 1, 1))})
    builder = _Builder(file, loader)
    root = _mark(file, node)
    builder.sources[()] = Source(root, root)
    data = builder.build(node, ())
    if builder.problems:
        raise SpecError(sorted(builder.problems, key=lambda p: (p.line, p.column)))
    return data, SourceMap(builder.sources)


def read_mapping(path: Path, file: str) -> tuple[dict[str, Any], SourceMap]:
    """Read a spec file whose top level must be a mapping; ``file`` is how it is shown."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError([Problem(file, 0, 0, "", "file not found")]) from None
    except IsADirectoryError:
        raise SpecError([Problem(file, 0, 0, "", "is a directory, not a spec file")]) from None
    except (OSError, UnicodeDecodeError) as error:
        raise SpecError([Problem(file, 0, 0, "", f"cannot read the file: {error}")]) from None
    data, sources = parse_text(text, file)
    if not isinstance(data, dict):
        what = "empty" if data is None else f"a {_kind_of(data)}"
        root = sources[()].key
        message = f"the top level must be a mapping of keys, but it is {what}"
        raise SpecError([Problem(file, root.line, root.column, "", message)])
    return data, sources


def _kind_of(value: Any) -> str:
    if isinstance(value, list):
        return "list"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int | float):
        return "number"
    return "string" if isinstance(value, str) else type(value).__name__
