"""The root of a spec file: scenario, sensing, actions, rewards, termination, algorithms and the
study sections (curriculum, evaluation, report; their models are in :mod:`uavspec.spec.study`)."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from uavspec.spec.base import StrictModel
from uavspec.spec.plugins import SensorSpec
from uavspec.spec.scenario import Scenario
from uavspec.spec.study import Curriculum, Evaluation, Report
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
    enabled: bool = Field(
        True,
        description="Train and evaluate it; false keeps the entry (and the stages' budgets and "
        "searches that name it) but leaves it out of the study, e.g. in a variant that extends "
        "a study to rerun one algorithm.",
    )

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
    curriculum: Curriculum | None = Field(
        None, description="Stages with search and carry-over; none: one stage 'main'."
    )
    evaluation: Evaluation | None = Field(
        None, description="Final test of the selected policies; none: 100 episodes, last stage."
    )
    report: Report | None = Field(None, description="Report title and paper reference numbers.")

    @property
    def active_algorithms(self) -> list[AlgorithmSpec]:
        """The algorithms the study trains: those not switched off with ``enabled: false``."""
        return [a for a in self.algorithms if a.enabled]

    def agent_sensors(self, agent_index: int = 0) -> list[Any]:
        agent = self.scenario.agents[agent_index]
        return list(agent.sensors if agent.sensors is not None else self.sensors)

    def agent_rewards(self, agent_index: int = 0) -> Rewards:
        agent = self.scenario.agents[agent_index]
        return agent.rewards if agent.rewards is not None else self.rewards
