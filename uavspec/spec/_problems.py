"""Turn pydantic validation errors into located :class:`~uavspec.errors.Problem` s a person
can act on: the dotted key, the line of the key (or its nearest written ancestor) and a
message that says what was expected and what was found."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pydantic import ValidationError
from pydantic_core import ErrorDetails

from uavspec.errors import Problem, did_you_mean
from uavspec.spec._modelpath import (
    LocPath,
    field_names,
    kind_label,
    literal_values,
    resolve_loc,
    tuple_length,
    union_members,
    unwrap,
)
from uavspec.spec._yaml import KeyPath, SourceMap

_NOUNS = {
    "int": "an integer",
    "float": "a number",
    "decimal": "a number",
    "bool": "true or false",
    "string": "a string",
    "list": "a list",
    "tuple": "a list",
    "set": "a list",
    "dict": "a mapping",
    "model": "a mapping",
    "model_attributes": "a mapping",
}
_BOUNDS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}


def show(value: Any, limit: int = 60) -> str:
    """A value as a person wrote it in YAML: ``'abc'``, ``1.5``, ``true``, ``null``, ``[1, 2]``."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif value is None:
        text = "null"
    elif isinstance(value, str):
        text = repr(value)
    elif isinstance(value, list | tuple):
        text = "[" + ", ".join(show(v, limit) for v in value) + "]"
    elif isinstance(value, dict):
        text = "{" + ", ".join(f"{k}: {show(v, limit)}" for k, v in value.items()) + "}"
    else:
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _noun(error_type: str) -> str | None:
    for suffix in ("_type", "_parsing"):
        if error_type.endswith(suffix):
            return _NOUNS.get(error_type[: -len(suffix)])
    return None


def _kind_message(members: list[Any], tag: Any, discriminator: str = "kind") -> str:
    label, known = kind_label(members, discriminator)
    what = f"{label} {discriminator}" if label and label != discriminator else discriminator
    return f"unknown {what} {show(tag)}{did_you_mean(str(tag), known)} (known: {', '.join(known)})"


def _literal(error: ErrorDetails, where: LocPath, parent: Any) -> str:
    value = error.get("input")
    allowed = [str(v) for v in literal_values(where.type)]
    if where.path and where.path[-1] == "kind" and parent is not None:
        return _kind_message([parent], value)
    hint = did_you_mean(str(value), allowed)
    return f"expected one of {', '.join(map(repr, allowed))}, got {show(value)}{hint}"


def _bound(error: ErrorDetails) -> str:
    ctx = error.get("ctx", {})
    for key, symbol in _BOUNDS.items():
        if key in ctx:
            bound = ctx[key]
            if isinstance(bound, float) and bound.is_integer():
                bound = int(bound)
            return f"must be {symbol} {bound}, got {show(error.get('input'))}"
    return error["msg"]


def _length(error: ErrorDetails, where: LocPath, data_value: Any) -> str:
    n = tuple_length(where.type)
    got = (
        len(data_value)
        if isinstance(data_value, list | tuple)
        else error.get("ctx", {}).get("actual_length")
    )
    if n is not None:
        return f"expected exactly {n} items, got {got}"
    ctx = error.get("ctx", {})
    if error["type"] == "too_short":
        return f"must have at least {ctx.get('min_length')} item(s), got {got}"
    return f"must have at most {ctx.get('max_length')} item(s), got {got}"


def _simple(error: ErrorDetails) -> str | None:
    """Messages that need only the error itself."""
    kind, ctx, got = error["type"], error.get("ctx", {}), show(error.get("input"))
    if kind == "int_from_float":
        return f"expected a whole number, got {got}"
    if kind == "finite_number":
        return f"expected a finite number, got {got}"
    if kind == "string_pattern_mismatch":
        return f"must match the pattern {ctx.get('pattern')!r}, got {got}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        return _bound(error)
    if kind in ("value_error", "assertion_error"):
        return str(ctx.get("error", error["msg"]))
    noun = _noun(kind)
    return None if noun is None else f"expected {noun}, got {got}"


def message(error: ErrorDetails, where: LocPath, parent_model: Any, value: Any) -> str:
    """The message for one error at ``where``; ``value`` is the data written there."""
    kind = error["type"]
    key = str(where.path[-1]) if where.path else ""
    bare, discriminator = unwrap(where.type)
    members = union_members(bare) or []
    tag_key = discriminator or "kind"
    handlers: dict[str, Callable[[], str]] = {
        "extra_forbidden": lambda: _unknown_key(key, parent_model),
        "missing": lambda: f"missing required key {key!r}",
        "union_tag_invalid": lambda: _kind_message(
            members, error.get("ctx", {}).get("tag"), tag_key
        ),
        "union_tag_not_found": lambda: _missing_tag(members, tag_key),
        "literal_error": lambda: _literal(error, where, parent_model),
        "too_short": lambda: _length(error, where, value),
        "too_long": lambda: _length(error, where, value),
    }
    if kind in handlers:
        return handlers[kind]()
    text = _simple(error)
    if text is not None:
        return text
    got = error.get("input")
    return error["msg"] if isinstance(got, dict) else f"{error['msg']}, got {show(got)}"


def _unknown_key(key: str, model: Any) -> str:
    names = field_names(model)
    hint = did_you_mean(key, names)
    if hint or not names:
        return f"unknown key {key!r}{hint}"
    return f"unknown key {key!r} (allowed: {', '.join(names)})"


def _missing_tag(members: list[Any], discriminator: str = "kind") -> str:
    _, known = kind_label(members, discriminator)
    return f"missing required key {discriminator!r} (one of: {', '.join(known)})"


def _lookup(data: Any, path: KeyPath) -> tuple[bool, Any]:
    """(whether ``path`` is written in ``data``, the value there or ``None``)."""
    for segment in path:
        in_dict = isinstance(data, dict) and segment in data
        in_list = isinstance(data, list) and isinstance(segment, int) and 0 <= segment < len(data)
        if not (in_dict or in_list):
            return False, None
        data = data[segment]
    return True, data


def _value_at(data: Any, path: KeyPath) -> Any:
    return _lookup(data, path)[1]


def _exists(data: Any, path: KeyPath) -> bool:
    return _lookup(data, path)[0]


def _one(error: ErrorDetails, root: Any, data: Any) -> tuple[KeyPath, str, bool, LocPath]:
    """(data path, message, whether to point at the value, resolved location) of one error."""
    where = resolve_loc(root, tuple(error["loc"]))
    path = where.path
    if error["type"] in ("union_tag_invalid", "union_tag_not_found"):
        tag_key = unwrap(where.type)[1] or "kind"
        return (*path, tag_key), message(error, where, None, None), True, where
    if error["type"] == "missing" and path and isinstance(_value_at(data, path[:-1]), list):
        # a fixed-length tuple given too few items: report the list, not the absent index
        where = resolve_loc(root, tuple(error["loc"])[:-1])
        error = {**error, "type": "too_short"}
        path = where.path
    parent = resolve_loc(root, tuple(error["loc"])[:-1]).type if path else None
    at_value = error["type"] not in ("extra_forbidden", "missing") and _exists(data, path)
    return path, message(error, where, unwrap(parent)[0], _value_at(data, path)), at_value, where


def problems_from(
    error: ValidationError, root: Any, data: Any, sources: SourceMap, prefix: KeyPath = ()
) -> list[Problem]:
    """Every error of ``root.model_validate(data)`` as a located problem (duplicates merged).

    ``prefix`` is where ``data`` sits in the whole spec (for a sub-model such as an algorithm).
    Errors from the members of a plain union (``int | tuple[int, int]``) are reduced to the
    member that got furthest, or merged into one "expected X or Y" message.
    """
    singles: list[tuple[KeyPath, str, bool]] = []
    unions: dict[KeyPath, list[tuple[ErrorDetails, KeyPath, str, bool, LocPath]]] = {}
    for detail in error.errors(include_url=False):
        path, text, at_value, where = _one(detail, root, data)
        if where.union_at is None:
            singles.append((path, text, at_value))
        else:
            unions.setdefault(path[: where.union_at], []).append(
                (detail, path, text, at_value, where)
            )
    for base, branches in unions.items():
        singles.extend(_merge_union(base, branches, data))
    problems: list[Problem] = []
    for path, text, at_value in singles:
        problem = sources.problem((*prefix, *path), text, at_value=at_value)
        if problem not in problems:
            problems.append(problem)
    return problems


def _breaks_rule(error: ErrorDetails) -> bool:
    return error["type"] in (
        "finite_number",
        "value_error",
        *(f"{k}_than{e}" for k in ("greater", "less") for e in ("", "_equal")),
    )


def _merge_union(
    base: KeyPath, branches: list[tuple[ErrorDetails, KeyPath, str, bool, LocPath]], data: Any
) -> list[tuple[KeyPath, str, bool]]:
    deepest = max(len(path) for _, path, _, _, _ in branches)
    if deepest > len(base):
        labels = {w.label for _, path, _, _, w in branches if len(path) == deepest}
        return [(p, t, v) for _, p, t, v, w in branches if w.label in labels]
    ruled = [(p, t, v) for d, p, t, v, _ in branches if _breaks_rule(d)]
    if ruled:  # the value has a member's type but breaks its rule (a bound, finiteness)
        return ruled
    nouns = [_noun(d["type"]) or d["msg"] for d, _, _, _, _ in branches]
    unique = list(dict.fromkeys(nouns))
    text = f"expected {' or '.join(unique)}, got {show(_value_at(data, base))}"
    return [(base, text, _exists(data, base))]
