"""Fly at another agent at full speed, aiming ahead of it by a lead time."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.policies.base import GameView
from uavspec.policies.facts import AgentFacts
from uavspec.policies.registry import SCRIPTS
from uavspec.policies.scripts._velocity import unit
from uavspec.policies.scripts.base import Script, ScriptConfig
from uavspec.sim.types import BodyState
from uavspec.spec.base import NonNegativeFloat, PositiveFloat


class PursueConfig(ScriptConfig):
    script: Literal["pursue"] = "pursue"
    other: str = Field(description="The agent pursued: another agent's `name`.")
    lead_time: NonNegativeFloat = Field(
        0.0, description="Aim at the other's position this far ahead along its velocity [s]."
    )
    speed: PositiveFloat | None = Field(
        None, description="Speed [m/s], capped at the agent's full speed; default: full speed."
    )


@SCRIPTS.register("pursue")
class Pursue(Script):
    """``v = s * unit(p_o + lead_time * v_o - p)``, ``s`` the full speed along that direction
    (or ``speed``); zero once the other is out of play (the pursuer brakes and holds)."""

    Config = PursueConfig
    config: PursueConfig

    def __init__(
        self, config: PursueConfig, agent: AgentFacts, agents: Mapping[str, AgentFacts]
    ) -> None:
        super().__init__(config, agent, agents)
        self.other = self.other_agent("other")

    def velocity(self, view: GameView, body: BodyState) -> np.ndarray:
        other = view.bodies[self.other]
        aim = other.position + self.config.lead_time * other.velocity
        direction = unit(aim - body.position)
        v = direction * self.speed(direction, self.config.speed)[:, None]
        return np.where(view.alive[self.other][:, None], v, 0.0)
