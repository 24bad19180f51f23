"""The contract of a script: a deterministic, batched rule from the game's bodies to actions.

A script computes a desired world-frame velocity (N, 3) [m/s] for its agent from a
:class:`~uavspec.policies.base.GameView` (it ignores the observation), and
:class:`~uavspec.policies.scripts._velocity.VelocityChannels` turns it into the agent's
``vx, vy, vz, yaw_rate`` channels. Scripts are pure numpy over the N games, with no randomness:
``deterministic`` changes nothing.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from uavspec.errors import UavspecError, did_you_mean
from uavspec.policies.base import GameView
from uavspec.policies.facts import AgentFacts
from uavspec.policies.scripts._velocity import VelocityChannels
from uavspec.sim.types import BodyState
from uavspec.spec.base import StrictModel


class ScriptConfig(StrictModel):
    """Fields every script has. Subclasses add ``script: Literal[...]`` and parameters; as a
    spec's policy source it reads ``{kind: scripted, script: <name>, ...parameters}``."""

    kind: Literal["scripted"] = Field("scripted", description="A scripted policy source.")


class Script(ABC):
    """One agent's script in N games; satisfies :class:`~uavspec.policies.base.Policy`.

    ``agent``: the facts of the agent driven; ``agents``: every agent of the game (what names
    such as ``other`` are checked against). An agent whose control mode no script commands
    raises :class:`~uavspec.errors.UavspecError` here, at construction.
    """

    Config: ClassVar[type[ScriptConfig]]

    def __init__(
        self, config: ScriptConfig, agent: AgentFacts, agents: Mapping[str, AgentFacts]
    ) -> None:
        self.config = config
        self.agent = agent
        self.agents = agents
        self.channels = VelocityChannels.of(agent, self.script)

    @property
    def script(self) -> str:
        """The script's registered name."""
        return str(getattr(self.config, "script"))  # noqa: B009

    def act(
        self, obs: np.ndarray, *, deterministic: bool = True, view: GameView | None = None
    ) -> np.ndarray:
        """Actions (N, 4) float32 in [-1, 1] for the games of ``view`` (``obs`` is unused)."""
        if view is None:
            raise UavspecError(
                f"script {self.script!r} of agent {self.agent.name!r} reads the game: pass"
                f" view=game.view({self.agent.name!r})"
            )
        if view.agent != self.agent.name:
            raise UavspecError(
                f"script {self.script!r} drives agent {self.agent.name!r}, but got the view of"
                f" agent {view.agent!r}"
            )
        body = view.bodies[self.agent.name]
        velocity = self.velocity(view, body)
        return self.channels.command(velocity, body).astype(np.float32)

    @abstractmethod
    def velocity(self, view: GameView, body: BodyState) -> np.ndarray:
        """(N, 3) the desired world-frame velocity [m/s] of the agent (``body``) now."""

    # --- helpers for scripts ---------------------------------------------------------------

    def other_agent(self, key: str) -> str:
        """The config's ``key``, checked to name another agent of the game."""
        name = str(getattr(self.config, key))
        others = [a for a in self.agents if a != self.agent.name]
        if name not in others:
            raise UavspecError(
                f"script {self.script!r} of agent {self.agent.name!r}: {key} must be another"
                f" agent of the game ({', '.join(others) or 'none'}), but got {key}={name!r}"
                f"{did_you_mean(name, others)}"
            )
        return name

    def speed(self, direction: np.ndarray, limit: float | None) -> np.ndarray:
        """(N,) the agent's full speed [m/s] along the unit ``direction`` (N, 3), at most
        ``limit`` (none when None)."""
        full = self.channels.full_speed(direction)
        return full if limit is None else np.minimum(full, limit)


__all__ = ["Script", "ScriptConfig"]
