"""``idle``: never commands anything (``none`` every step), a sanity baseline."""

from __future__ import annotations

from uavspec.fleet.config import FleetGame
from uavspec.fleet.scripts.base import FleetScript, no_commands
from uavspec.fleet.scripts.registry import SCRIPTS
from uavspec.fleet.types import Commands, FleetState


class IdleScript(FleetScript):
    """``none`` in every game."""

    def act(self, state: FleetState, side: int, game: FleetGame) -> Commands:
        return no_commands(state.alive.shape[0])


@SCRIPTS.register("idle")
def idle(*, seed: int = 0) -> IdleScript:
    return IdleScript()
