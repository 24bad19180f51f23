"""What a policy source is built against: the static facts of every agent of a game.

A script needs an agent's dynamics (which channels command what, at what scale) and the world's
box; a checkpoint needs the agent's observation and action sizes. :func:`game_facts` reads them
from a :class:`~uavspec.envs.game.BatchedGame`, :func:`spec_facts` from a spec alone (before
any game exists), :func:`world_facts` from a compiled world; nothing here steps a simulator.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from uavspec.envs.spaces import AgentSpaces
from uavspec.sim.types import SceneInfo

if TYPE_CHECKING:
    from uavspec.envs.game import BatchedGame
    from uavspec.sim.world import World
    from uavspec.spec.models import Spec


@dataclass(frozen=True)
class AgentFacts:
    """One agent of a game: ``name``, its ``dynamics`` config (a dynamics plugin's ``Config``),
    its ``scene`` (world box, ground, ceiling, body radius, action channels) and ``spaces``."""

    name: str
    dynamics: Any
    scene: SceneInfo
    spaces: AgentSpaces

    @property
    def control(self) -> str:
        """The dynamics' control mode (``velocity``, ``acceleration``, ``attitude``, ...)."""
        return str(getattr(self.dynamics, "control", "?"))

    @property
    def kind(self) -> str:
        """The dynamics' ``kind`` (``point_mass``, ``quadrotor``)."""
        return str(getattr(self.dynamics, "kind", "?"))


def world_facts(world: World, spaces: Mapping[str, AgentSpaces]) -> dict[str, AgentFacts]:
    """Agent name -> :class:`AgentFacts` of a compiled ``world``, in scenario order."""
    out = {}
    for name in world.agents:
        group = world.groups[world.place(name)[0]]
        out[name] = AgentFacts(name, group.dynamics.config, group.scene, spaces[name])
    return out


def game_facts(game: BatchedGame) -> dict[str, AgentFacts]:
    """Agent name -> :class:`AgentFacts` of every agent of ``game``."""
    return world_facts(game.world, game.spaces)


def spec_facts(spec: Spec) -> dict[str, AgentFacts]:
    """Agent name -> :class:`AgentFacts` of a game of ``spec``, compiled without a game (the
    same facts as :func:`game_facts` of a ``BatchedGame(spec, ...)``)."""
    from uavspec.envs.compiler import compile_world
    from uavspec.envs.spaces import agent_spaces

    world = compile_world(spec)
    spaces = {a.name: agent_spaces(spec, i) for i, a in enumerate(spec.scenario.agents)}
    return world_facts(world, spaces)


__all__ = ["AgentFacts", "game_facts", "spec_facts", "world_facts"]
