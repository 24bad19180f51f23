"""Walk the spec models' type annotations along a path: which model, field or union is there.

Two walks: along a pydantic error location (where a discriminated union inserts its tag and a
plain union inserts a member label) and along a data key path (where a discriminated union's
member is picked by the ``kind`` found in the data).
"""

from __future__ import annotations

import re
import types
from dataclasses import dataclass
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel, Field
from pydantic.fields import FieldInfo

from uavspec.rewards import REWARD_TERMS
from uavspec.sensors import SENSORS
from uavspec.sim.dynamics import DYNAMICS
from uavspec.spec._yaml import KeyPath

_PLUGIN_LABELS = ((DYNAMICS, "dynamics"), (SENSORS, "sensor"), (REWARD_TERMS, "reward term"))


def unwrap(t: Any) -> tuple[Any, str | None]:
    """Strip ``Annotated`` and ``| None``; return the bare type and its discriminator, if any."""
    discriminator = None
    while True:
        origin = get_origin(t)
        if origin is Annotated:
            args = get_args(t)
            for meta in args[1:]:
                if isinstance(meta, FieldInfo) and isinstance(meta.discriminator, str):
                    discriminator = meta.discriminator
            t = args[0]
        elif origin in (Union, types.UnionType):
            members = [a for a in get_args(t) if a is not type(None)]
            if len(members) != 1:
                return t, discriminator
            t = members[0]
        else:
            return t, discriminator


def union_members(t: Any) -> list[Any] | None:
    """The non-None members of a union with several of them, else ``None``."""
    if get_origin(t) not in (Union, types.UnionType):
        return None
    return [unwrap(a)[0] for a in get_args(t) if a is not type(None)]


def is_model(t: Any) -> bool:
    return isinstance(t, type) and issubclass(t, BaseModel)


def field_names(t: Any) -> list[str]:
    """Field names of a model type (empty for anything else)."""
    t = unwrap(t)[0]
    return list(t.model_fields) if is_model(t) else []


def literal_values(t: Any) -> list[Any]:
    t = unwrap(t)[0]
    return list(get_args(t)) if get_origin(t) is Literal else []


def tags(member: Any, discriminator: str) -> list[str]:
    """The tag values a union member accepts (its ``Literal`` discriminator field)."""
    if not is_model(member) or discriminator not in member.model_fields:
        return []
    return [str(v) for v in literal_values(member.model_fields[discriminator].annotation)]


def member_for_tag(members: list[Any], discriminator: str, tag: Any) -> Any:
    for member in members:
        if str(tag) in tags(member, discriminator):
            return member
    return Any


def child(t: Any, segment: str | int) -> Any:
    """The annotated type of ``t[segment]`` (``Any`` when it is not known)."""
    t = unwrap(t)[0]
    origin, args = get_origin(t), get_args(t)
    if is_model(t):
        info = t.model_fields.get(str(segment))
        if info is None:
            return Any
        if isinstance(info.discriminator, str):
            return Annotated[info.annotation, Field(discriminator=info.discriminator)]
        return info.annotation
    if origin is list and args:
        return args[0]
    if origin is tuple and args:
        if len(args) == 2 and args[1] is Ellipsis:
            return args[0]
        if isinstance(segment, int) and 0 <= segment < len(args):
            return args[segment]
        return Any
    if origin is dict and len(args) == 2:
        return args[1]
    return Any


def tuple_length(t: Any) -> int | None:
    """The fixed length of a ``tuple[X, Y, Z]`` type, else ``None``."""
    t = unwrap(t)[0]
    args = get_args(t)
    if get_origin(t) is tuple and args and Ellipsis not in args:
        return len(args)
    return None


@dataclass(frozen=True)
class LocPath:
    """An error location resolved against the models.

    ``path`` is the data key path (tags, member labels and ``[key]`` dropped); ``type`` the
    annotated type there; ``union_at`` the length of ``path`` where a plain union's member
    label was dropped (``None`` if none was), with that ``label``.
    """

    path: KeyPath
    type: Any
    union_at: int | None = None
    label: str = ""


def resolve_loc(root: Any, loc: tuple[str | int, ...]) -> LocPath:
    """Follow a pydantic error ``loc`` from the ``root`` model."""
    t: Any = root
    path: list[str | int] = []
    union_at: int | None = None
    label = ""
    for segment in loc:
        bare, discriminator = unwrap(t)
        members = union_members(bare)
        if members is not None:
            if discriminator is not None:
                t = member_for_tag(members, discriminator, segment)
            else:
                if union_at is None:
                    union_at, label = len(path), str(segment)
                # a number-or-distribution field: follow its mapping member
                tagged = str(segment).startswith("tagged-union[")
                t = _tagged_member(bare) if tagged else Any
            continue
        if segment == "[key]":
            continue
        path.append(segment)
        t = child(bare, segment)
    return LocPath(tuple(path), t, union_at, label)


def _tagged_member(union: Any) -> Any:
    """The discriminated union among a plain union's members (``Any`` if none or several)."""
    found = [a for a in get_args(union) if unwrap(a)[1] is not None]
    return found[0] if len(found) == 1 else Any


def type_at(root: Any, path: KeyPath, data: Any) -> Any:
    """The annotated type at a data ``path``, picking union members by the data's tags."""
    t = root
    for segment in path:
        t = _pick_by_data(t, data)
        t = child(t, segment)
        data = _step(data, segment)
    return _pick_by_data(t, data)


def _pick_by_data(t: Any, data: Any) -> Any:
    bare, discriminator = unwrap(t)
    members = union_members(bare)
    if members is None:
        return t
    if discriminator is not None and isinstance(data, dict) and discriminator in data:
        return member_for_tag(members, discriminator, data[discriminator])
    return Any


def _step(data: Any, segment: str | int) -> Any:
    if isinstance(data, dict):
        return data.get(str(segment))
    if isinstance(data, list) and isinstance(segment, int) and 0 <= segment < len(data):
        return data[segment]
    return None


def kind_label(members: list[Any], discriminator: str = "kind") -> tuple[str, list[str]]:
    """What the models are kinds of (``"dynamics"``, ``"spawn"``) and every known kind.

    Plugin configs are named after their registry; other unions after the common ending of
    their class names (``FixedSpawn``, ``UniformBoxSpawn`` -> ``spawn``).
    """
    for registry, label in _PLUGIN_LABELS:
        configs = {getattr(cls, "Config", None) for _, cls in registry.items()}
        if any(m in configs for m in members):
            return label, registry.names()
    known = sorted({tag for m in members for tag in tags(m, discriminator)})
    words = [re.findall(r"[A-Z][a-z0-9]*", m.__name__) for m in members if is_model(m)]
    common: list[str] = []
    while words and all(len(w) > len(common) for w in words):
        last = {w[-1 - len(common)] for w in words}
        if len(last) != 1 or (len(words) == 1 and common):
            break
        common.insert(0, last.pop())
    return " ".join(w.lower() for w in common), known
