"""The root of a spec file. Sections past ``termination`` are validated by their own issues'
models and stay loose (extra keys allowed) until then; their place in the schema is fixed."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from uavspec.spec.base import StrictModel
from uavspec.spec.plugins import SensorSpec
from uavspec.spec.scenario import Scenario
from uavspec.spec.task import Actions, Rewards, Termination


class LooseSection(BaseModel):
    """A section whose schema is not yet fixed: any mapping."""

    model_config = ConfigDict(extra="allow", frozen=True)


class AlgorithmSpec(BaseModel):
    """One algorithm to train: ``kind`` picks the implementation, the rest are hyperparameters
    (checked against that algorithm's own model when the spec is loaded)."""

    model_config = ConfigDict(extra="allow", frozen=True)

    kind: str = Field(description="Algorithm kind, e.g. ppo, reinforce, sac, ddpg.")
    name: str | None = Field(None, description="Unique name in the study; default: kind.")

    @property
    def label(self) -> str:
        return self.name or self.kind

    @property
    def hyperparameters(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


class Spec(StrictModel):
    """A whole study: one scenario, what the agents sense and are rewarded for, how they learn."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="Study name (used in paths).")
    seed: int = Field(0, ge=0, description="Master seed; every generator derives from it.")
    description: str = Field("", description="Free text for reports.")
    scenario: Scenario
    sensors: list[SensorSpec] = Field(min_length=1, description="Observation sensors, in order.")
    actions: Actions = Field(default_factory=Actions)
    rewards: Rewards
    termination: Termination = Field(default_factory=Termination)
    algorithms: list[AlgorithmSpec] = Field(default_factory=list)
    curriculum: LooseSection | None = None
    evaluation: LooseSection | None = None
    report: LooseSection | None = None

    def agent_sensors(self, agent_index: int = 0) -> list[Any]:
        agent = self.scenario.agents[agent_index]
        return list(agent.sensors if agent.sensors is not None else self.sensors)

    def agent_rewards(self, agent_index: int = 0) -> Rewards:
        agent = self.scenario.agents[agent_index]
        return agent.rewards if agent.rewards is not None else self.rewards
