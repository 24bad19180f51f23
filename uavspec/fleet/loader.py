"""Load a fleet game file: safe YAML with line marks, then :class:`FleetGame` validation.

>>> game = load_fleet_game("specs/song2023/game_small.yaml")

The file's top level holds :class:`FleetGame` fields (omitted ones keep their defaults). Every
problem (bad YAML, an unknown key, a value out of range, a failed cross-field rule) is raised as
one :class:`~uavspec.errors.SpecError` listing each as ``file:line:column: key.path: message``.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationError

from uavspec.errors import SpecError
from uavspec.fleet.config import FleetGame
from uavspec.spec._problems import problems_from
from uavspec.spec._yaml import read_mapping

__all__ = ["load_fleet_game"]


def load_fleet_game(path: str | Path) -> FleetGame:
    """The :class:`FleetGame` of the YAML file ``path``; raises :class:`SpecError`."""
    data, sources = read_mapping(Path(path), str(path))
    try:
        return FleetGame.model_validate(data)
    except ValidationError as error:
        problems = problems_from(error, FleetGame, data, sources)
        raise SpecError(sorted(problems, key=lambda p: (p.line, p.column, p.key))) from None
