"""The fleet script registry: ``name`` -> :class:`~uavspec.fleet.scripts.base.ScriptFactory`.
The scripts (one file each in :mod:`uavspec.fleet.scripts`) register themselves when that
package is imported; :func:`make_script` imports it first."""

from __future__ import annotations

from typing import TYPE_CHECKING

from uavspec.registry import Registry

if TYPE_CHECKING:
    from uavspec.fleet.scripts.base import FleetScript, ScriptFactory

SCRIPTS: Registry[ScriptFactory] = Registry("fleet script")


def make_script(name: str, *, seed: int = 0) -> FleetScript:
    """A new script ``name`` seeded by ``seed``; unknown names raise
    :class:`~uavspec.errors.UnknownKindError` with a did-you-mean hint."""
    import uavspec.fleet.scripts  # noqa: F401 - registers every script file

    return SCRIPTS.get(name)(seed=seed)


__all__ = ["SCRIPTS", "make_script"]
