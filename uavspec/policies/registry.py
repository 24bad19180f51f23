"""The script registry: ``script`` name -> :class:`~uavspec.policies.scripts.base.Script`
subclass. The scripts (one file each in :mod:`uavspec.policies.scripts`) register themselves
when that package is imported; :func:`script_class` imports it first."""

from __future__ import annotations

from typing import TYPE_CHECKING

from uavspec.registry import Registry

if TYPE_CHECKING:
    from uavspec.policies.scripts.base import Script

SCRIPTS: Registry[type[Script]] = Registry("script")


def script_class(name: str) -> type[Script]:
    """The registered script ``name`` (every script file imported); unknown names raise
    :class:`~uavspec.errors.UnknownKindError` with a did-you-mean hint."""
    import uavspec.policies.scripts  # noqa: F401 - registers every script file

    return SCRIPTS.get(name)


__all__ = ["SCRIPTS", "script_class"]
