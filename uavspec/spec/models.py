"""The root of a spec file: scenario, sensing, actions, rewards, termination, algorithms and the
study sections (curriculum, evaluation, report; their models are in :mod:`uavspec.spec.study`)."""

from __future__ import annotations

import functools
from typing import Annotated, Any, Union

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    GetJsonSchemaHandler,
    TypeAdapter,
    create_model,
    model_validator,
)
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import CoreSchema

from uavspec.spec.base import StrictModel
from uavspec.spec.plugins import OutcomeSpec, SensorSpec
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

    @classmethod
    def __get_pydantic_json_schema__(
        cls, core_schema: CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        """In the JSON Schema an entry is one of the registered algorithm configs (with
        ``enabled``), chosen by ``kind``: editors complete and document every hyperparameter.
        At load time the entry is checked against the same config models."""
        entries = algorithm_entries()
        if not entries:
            return handler(core_schema)
        union: Any = Annotated[Union[tuple(entries)], Field(discriminator="kind")]  # noqa: UP007
        schema = handler(TypeAdapter(union).core_schema)
        return {"description": _ENTRY_DOC, **schema}


_ENTRY_DOC = (
    "One algorithm to train: `kind` picks the implementation (and its hyperparameters), "
    "`name` labels it in the study, `enabled` switches it off."
)


def algorithm_entries() -> tuple[type[BaseModel], ...]:
    """Per registered algorithm kind, its config model plus ``enabled``: the schema of an
    ``algorithms`` entry of that kind (named like the config, e.g. ``PPOConfig``)."""
    from uavspec.algos import ALGORITHM_CONFIGS

    return _entries(tuple(ALGORITHM_CONFIGS.items()))


@functools.cache
def _entries(configs: tuple[tuple[str, type[BaseModel]], ...]) -> tuple[type[BaseModel], ...]:
    enabled = AlgorithmSpec.model_fields["enabled"]
    entries = []
    for kind, config in configs:
        summary = (config.__doc__ or "").strip().split("\n")[0]
        tag: Any = config.model_fields["kind"].annotation  # Literal["<kind>"]
        entry = create_model(
            config.__name__,
            __base__=config,
            __doc__=config.__doc__,
            __module__=config.__module__,
            kind=(tag, Field(description=f"{kind}: {summary}")),  # required, as at load time
            enabled=(bool, Field(True, description=enabled.description)),
        )
        entries.append(entry)
    return tuple(entries)


class Spec(StrictModel):
    """A whole study: one scenario, what the agents sense and are rewarded for, how they learn."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="Study name (used in paths).")
    seed: int = Field(0, ge=0, description="Master seed; every generator derives from it.")
    description: str = Field("", description="Free text for reports.")
    scenario: Scenario
    sensors: list[SensorSpec] | None = Field(
        None,
        min_length=1,
        description="Observation sensors, in order: every agent's that names none of its own "
        "(required unless every agent names its own).",
        exclude_if=lambda value: value is None,
    )
    actions: Actions = Field(default_factory=Actions)
    rewards: Rewards | None = Field(
        None,
        description="Reward terms of every agent that names none of its own (required unless "
        "every agent names its own).",
        exclude_if=lambda value: value is None,
    )
    termination: Termination = Field(default_factory=Termination)
    outcomes: list[OutcomeSpec] = Field(
        default_factory=list,
        description="How a game of several agents ends and who wins: conditions tested in "
        "order after every step, the first that fires decides (`info['outcome']`); played by "
        "the multi-agent envs only (uavspec.envs.game).",
        exclude_if=lambda value: not value,  # one-agent specs dump (and hash) as before
    )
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

    @model_validator(mode="after")
    def _every_agent_sensed_and_rewarded(self) -> Spec:
        for what in ("sensors", "rewards"):
            if getattr(self, what) is not None:
                continue
            bare = [a.name for a in self.scenario.agents if getattr(a, what) is None]
            if bare:
                raise ValueError(
                    f"missing required key '{what}': agents {bare} name no {what} of their "
                    f"own, so the spec needs its spec-wide '{what}'"
                )
        return self

    def agent_sensors(self, agent_index: int = 0) -> list[Any]:
        agent = self.scenario.agents[agent_index]
        chosen = agent.sensors if agent.sensors is not None else self.sensors
        assert chosen is not None  # the validator's promise
        return list(chosen)

    def agent_rewards(self, agent_index: int = 0) -> Rewards:
        agent = self.scenario.agents[agent_index]
        chosen = agent.rewards if agent.rewards is not None else self.rewards
        assert chosen is not None  # the validator's promise
        return chosen
