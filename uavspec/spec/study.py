"""The study sections of a spec: ``curriculum`` (stages, search, selection, carry-over),
``evaluation`` (the final test) and ``report`` (title, paper reference numbers).

A spec without a curriculum is one stage ``main`` with one trial and no search.

>>> stage = Stage(name="near", trials=4, budget=Budget(total_timesteps=50_000))
>>> stage.budget_for("ppo").total_timesteps
50000
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, model_validator

from uavspec.spec.base import StrictModel

# --- search spaces ---------------------------------------------------------------------

Scalar = bool | int | float | str | None


class UniformParam(StrictModel):
    """A float uniform in ``[low, high]`` (on a grid of ``step`` when it is set)."""

    kind: Literal["uniform"] = "uniform"
    low: float = Field(description="Lower bound (inclusive).")
    high: float = Field(description="Upper bound (inclusive).")
    step: float | None = Field(None, gt=0, description="Grid spacing; null: continuous.")

    @model_validator(mode="after")
    def _ordered(self) -> UniformParam:
        if self.low > self.high:
            raise ValueError(f"low must be <= high, but got low={self.low}, high={self.high}")
        return self


class LogUniformParam(StrictModel):
    """A positive float whose logarithm is uniform in ``[ln low, ln high]``."""

    kind: Literal["log_uniform"] = "log_uniform"
    low: float = Field(gt=0, description="Lower bound (inclusive, > 0).")
    high: float = Field(gt=0, description="Upper bound (inclusive).")

    @model_validator(mode="after")
    def _ordered(self) -> LogUniformParam:
        if self.low > self.high:
            raise ValueError(f"low must be <= high, but got low={self.low}, high={self.high}")
        return self


class IntParam(StrictModel):
    """An integer in ``[low, high]`` on a grid of ``step`` (log-uniform with ``log``)."""

    kind: Literal["int"] = "int"
    low: int = Field(description="Lower bound (inclusive).")
    high: int = Field(description="Upper bound (inclusive).")
    step: int = Field(1, ge=1, description="Grid spacing.")
    log: bool = Field(False, description="Sample the logarithm uniformly (needs step 1).")

    @model_validator(mode="after")
    def _ordered(self) -> IntParam:
        if self.low > self.high:
            raise ValueError(f"low must be <= high, but got low={self.low}, high={self.high}")
        if self.log and (self.step != 1 or self.low < 1):
            raise ValueError("log: true needs step 1 and low >= 1")
        return self


class CategoricalParam(StrictModel):
    """One of ``choices`` (plain values: numbers, strings, booleans, null)."""

    kind: Literal["categorical"] = "categorical"
    choices: list[Scalar] = Field(min_length=1, description="The values to choose from.")


class FixedParam(StrictModel):
    """A value set for this stage without searching (any YAML value)."""

    kind: Literal["fixed"] = "fixed"
    value: Any = Field(description="The hyperparameter's value in this stage.")


class PerTrialParam(StrictModel):
    """A fixed value per trial slot, no search: slot ``k`` trains with ``values[k]`` (to replay
    published settings trial by trial). Needs one value per planned trial of the stage."""

    kind: Literal["per_trial"] = "per_trial"
    values: list[Scalar] = Field(min_length=1, description="The value of each trial slot.")


SearchParam = Annotated[
    UniformParam | LogUniformParam | IntParam | CategoricalParam | FixedParam | PerTrialParam,
    Field(discriminator="kind"),
]


# --- one stage ---------------------------------------------------------------------------


class Budget(StrictModel):
    """How long one trial trains; unset fields keep the algorithm config's own budget."""

    total_timesteps: int | None = Field(None, ge=1, description="Env steps per trial.")
    num_episodes: int | None = Field(
        None, ge=1, description="Training episodes per trial (algorithms with num_episodes)."
    )


class Sampler(StrictModel):
    """The Optuna sampler; seeded per trial slot from the spec seed (see the study runner)."""

    kind: Literal["tpe", "random"] = Field("tpe", description="TPE (Bayesian) or random search.")
    n_startup_trials: int = Field(
        10, ge=0, description="TPE: random trials before the model is used."
    )


class Pruner(StrictModel):
    """Stop unpromising trials early from their periodic evaluations (Optuna's median rule)."""

    kind: Literal["median", "none"] = Field("median", description="Median pruner, or none.")
    n_startup_trials: int = Field(5, ge=0, description="Completed trials before pruning starts.")
    n_warmup_steps: int = Field(
        0, ge=0, description="Env steps of a trial before it may be pruned."
    )


_METRIC_PATTERN = r"^[A-Za-z0-9_]+(/[A-Za-z0-9_.]+)+$"
NonNegativeInt = Annotated[int, Field(ge=0)]


class TieBreaker(StrictModel):
    """A metric that decides between trials whose select metric ties (mean over the same
    ``last_k`` evaluations as the select metric)."""

    metric: str = Field(
        pattern=_METRIC_PATTERN,
        description="Evaluation metric, as select.metric, e.g. charts/episodic_return.",
    )
    mode: Literal["max", "min"] = Field("max", description="Larger or smaller is better.")


class Select(StrictModel):
    """Which trial of a stage is the best: ``mode`` of the mean of ``metric`` over each
    trial's last ``last_k`` evaluations (a larger ``last_k`` favours stable learners); trials
    that tie are ranked by ``tie_breakers`` in order, then by the lowest slot. ``slot`` pins
    the carried trial instead (a replay of published choices)."""

    metric: str = Field(
        "eval/success_rate",
        pattern=_METRIC_PATTERN,
        description="Evaluation metric: eval/* (deterministic evaluation episodes) or charts/* "
        "(the last 100 training episodes), e.g. eval/success_rate, eval/episodic_return, "
        "eval/outcomes/crash_obstacle (fraction of evaluation episodes; charts/outcomes/* for "
        "training episodes).",
    )
    mode: Literal["max", "min"] = Field("max", description="Larger or smaller is better.")
    last_k: int = Field(1, ge=1, description="Evaluations averaged (the stability criterion).")
    tie_breakers: list[TieBreaker] = Field(
        default_factory=list,
        description="Metrics that decide, in order, between trials whose metric ties exactly; "
        "after them the lowest slot wins.",
    )
    slot: NonNegativeInt | dict[str, NonNegativeInt] | None = Field(
        None,
        description="Select this trial slot whatever the metrics, or a slot per algorithm "
        "label (each < the stage's trials); the metric is still the trials' Optuna objective. "
        "If the slot did not finish (or --quick dropped it) the metric rule selects.",
    )

    def for_label(self, label: str) -> Select:
        """This rule for algorithm ``label``: ``slot`` an int (its entry) or None."""
        if not isinstance(self.slot, dict):
            return self
        return self.model_copy(update={"slot": self.slot.get(label)})


class Advance(StrictModel):
    """End a trial early once it has mastered the stage: the mean of ``metric`` over the last
    ``episodes`` training episodes is >= ``threshold`` (checked at every evaluation)."""

    metric: Literal["success_rate", "episodic_return", "episode_length"] = Field(
        "success_rate", description="Per-episode training metric."
    )
    threshold: float = Field(description="Value the mean must reach (success rate in [0, 1]).")
    episodes: int = Field(100, ge=1, description="Training episodes in the window.")


class ScheduleSegment(StrictModel):
    """One piece of a parameter schedule: ``path`` drawn uniformly from ``[low, high]`` per
    episode until an episode or step count (the last segment may run to the end)."""

    path: str = Field(
        description="Dotted path of a per-env parameter, e.g. scenario.parameters.R (a named "
        "scenario parameter that spawns read) or scenario.wind.speed."
    )
    low: float = Field(description="Lower bound of the per-episode draw.")
    high: float = Field(description="Upper bound of the per-episode draw.")
    until_episode: int | None = Field(
        None,
        ge=1,
        description="Current until this many episodes have finished since the stage began "
        "(summed over the envs).",
    )
    until_step: int | None = Field(
        None,
        ge=1,
        description="Current until this many env steps were taken since the stage began "
        "(summed over the envs).",
    )

    @model_validator(mode="after")
    def _valid(self) -> ScheduleSegment:
        if self.low > self.high:
            raise ValueError(f"low must be <= high, but got low={self.low}, high={self.high}")
        if self.until_episode is not None and self.until_step is not None:
            raise ValueError("give at most one of until_episode and until_step")
        return self


def _hyperparameter_names(schema: dict[str, Any]) -> None:
    """JSON Schema: a search block's keys are hyperparameter names of some algorithm (the
    loader checks them against the labelled algorithm's own)."""
    from uavspec.algos import ALGORITHM_CONFIGS
    from uavspec.algos.registry import hyperparameter_names

    names = {n for _, config in ALGORITHM_CONFIGS.items() for n in hyperparameter_names(config)}
    inner = schema.get("additionalProperties")
    if names and isinstance(inner, dict):
        inner["propertyNames"] = {"enum": sorted(names)}


class Stage(StrictModel):
    """One curriculum stage: the base spec changed by ``overrides``, searched over ``trials``
    candidates per algorithm, the best selected and carried into the next stage."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="Stage name (used in paths).")
    overrides: dict[str, Any] = Field(
        default_factory=dict,
        description="Dotted paths into the spec (scenario, sensors, actions, rewards, "
        "termination), as in the top-level overrides.",
    )
    trials: int = Field(1, ge=1, description="Candidate trials per algorithm.")
    budget: Budget = Field(default_factory=Budget, description="Budget of every algorithm.")
    budgets: dict[str, Budget] = Field(
        default_factory=dict, description="Budget per algorithm label (replaces `budget`)."
    )
    search: dict[str, dict[str, SearchParam]] = Field(
        default_factory=dict,
        description="Per algorithm label: hyperparameter name -> search space.",
        json_schema_extra=_hyperparameter_names,
    )
    sampler: Sampler = Field(default_factory=Sampler, description="Optuna sampler.")
    pruner: Pruner = Field(default_factory=Pruner, description="Optuna pruner.")
    eval_every: int | None = Field(
        None, ge=1, description="Env steps between evaluations; null: 10 per trial."
    )
    eval_episodes: int = Field(
        20, ge=0, description="Deterministic episodes per evaluation; 0: training episodes."
    )
    select: Select = Field(default_factory=Select, description="How the best trial is chosen.")
    carry: Literal["best", "none"] = Field(
        "best", description="Start every trial of the next stage from this stage's selected one."
    )
    advance: Advance | None = Field(None, description="End a trial once the stage is mastered.")
    parameter_schedule: list[ScheduleSegment] = Field(
        default_factory=list,
        description="Per-episode parameter intervals that switch at episode or step counts: "
        "each segment's path (a per-env parameter: a named scenario parameter "
        "`scenario.parameters.<name>`, sensor noise/dropout, wind, airframe factors, fixed "
        "obstacles' sizes/yaw) is drawn per env at each episode start uniformly from "
        "[low, high] of its current segment; a segment lasts until the training env's count "
        "of finished episodes (summed over its envs) reaches until_episode, or its env steps "
        "until_step; a path's last segment runs to the end. Training only: evaluation envs "
        "keep the stage's value of the path.",
    )

    def budget_for(self, label: str) -> Budget:
        """The budget of algorithm ``label`` in this stage."""
        return self.budgets.get(label, self.budget)

    def search_for(self, label: str) -> dict[str, Any]:
        """The search space of algorithm ``label`` (empty: no search)."""
        return dict(self.search.get(label, {}))


class Curriculum(StrictModel):
    """Stages run in order; every algorithm goes through all of them with matched seeds."""

    stages: list[Stage] = Field(min_length=1, description="Stages, easiest first.")


MAIN_STAGE = Stage(name="main")
"""The single stage of a spec without a curriculum: one trial, no search."""


def stages_of(curriculum: Curriculum | None) -> list[Stage]:
    """The stages of a curriculum, or ``[MAIN_STAGE]`` without one."""
    return list(curriculum.stages) if curriculum is not None else [MAIN_STAGE]


# --- evaluation and report ----------------------------------------------------------------


EVALUATION_SCENARIO = "evaluation"
"""The name of the one scenario of an evaluation without ``scenarios`` (its own fields)."""


class EvaluationScenario(StrictModel):
    """One named cell of the evaluation set.

    Its scenario is ``spec`` (a spec file, relative to the file that names it), else the
    evaluation's base (``evaluation.spec`` or the last stage), with ``evaluation.overrides``
    and then its own ``overrides`` applied over it. With
    ``layouts`` the cell has that many fixed tree layouts, each with its own
    ``scenario.obstacles.layout_seed`` derived from the evaluation seed and the cell's name,
    and ``episodes / layouts`` start and target draws around each.
    """

    name: str = Field(
        pattern=r"^[A-Za-z0-9_.-]+$", description="Scenario name (results, reports, --scenario)."
    )
    spec: str | None = Field(
        None, description="Spec file of this scenario; null: evaluation.spec or the last stage."
    )
    overrides: dict[str, Any] = Field(
        default_factory=dict, description="Dotted-path changes applied over the scenario's spec."
    )
    episodes: int | None = Field(
        None, ge=1, description="Episodes of this scenario; null: evaluation.episodes."
    )
    layouts: int | None = Field(
        None,
        ge=1,
        description="Fixed tree layouts (each its own layout_seed; episodes must be a multiple); "
        "null: the spec's own layout rule (a new random layout every episode, or its seed).",
    )
    set: Literal["development", "final"] = Field(
        "final",
        description="development: used while building the study; final: the held-out suite, "
        "run once at the end.",
    )

    @model_validator(mode="after")
    def _divisible(self) -> EvaluationScenario:
        if self.episodes is not None and self.layouts is not None and self.episodes % self.layouts:
            raise ValueError(
                f"episodes must be a multiple of layouts, but got episodes={self.episodes}, "
                f"layouts={self.layouts}"
            )
        return self


class Evaluation(StrictModel):
    """The final test of each algorithm's selected policy, in unseen scenarios.

    The scenario is ``spec`` (a spec file, relative to the file that names it) or else the
    last stage's spec, with ``overrides`` applied on top (e.g. other start positions). Without
    ``scenarios`` that is the one scenario, named ``evaluation``, with ``episodes`` and
    ``layouts``; with ``scenarios`` it is their base and each named cell is evaluated.
    """

    spec: str | None = Field(None, description="Spec file of the evaluation scenario.")
    overrides: dict[str, Any] = Field(
        default_factory=dict, description="Dotted-path changes for the evaluation scenario."
    )
    episodes: int = Field(100, ge=1, description="Evaluation episodes (per scenario by default).")
    layouts: int | None = Field(
        None, ge=1, description="Fixed tree layouts of the scenario named `evaluation`."
    )
    scenarios: list[EvaluationScenario] = Field(
        default_factory=list,
        description="Named evaluation scenarios (development and final sets); empty: the one "
        "scenario `evaluation` made of this section's own fields.",
    )
    num_envs: int | None = Field(None, ge=1, description="Parallel envs; null: min(episodes, 100).")
    deterministic: bool = Field(True, description="Mean action instead of sampling.")
    seed: int | None = Field(None, ge=0, description="Env seed; null: spec seed + 1.")
    repeat_seeds: list[Annotated[int, Field(ge=0)]] = Field(
        default_factory=list,
        description="Retrain the selected chain with each of these seeds and evaluate it.",
    )
    trajectories: int = Field(5, ge=0, description="Episodes whose paths are kept for plots.")

    @model_validator(mode="after")
    def _scenarios(self) -> Evaluation:
        names = [s.name for s in self.scenarios]
        for name in names:
            if names.count(name) > 1:
                raise ValueError(f"duplicate scenario name {name!r}; give each a unique name")
        for cell in self.scenario_list:  # cells with their own episodes checked themselves
            if cell.layouts is not None and self.episodes % cell.layouts and not cell.episodes:
                raise ValueError(
                    f"scenario {cell.name!r}: evaluation.episodes must be a multiple of its "
                    f"layouts, but got episodes={self.episodes}, layouts={cell.layouts}"
                )
        return self

    @property
    def envs(self) -> int:
        return self.num_envs or min(self.episodes, 100)

    @property
    def scenario_list(self) -> list[EvaluationScenario]:
        """The named scenarios, or the one scenario ``evaluation`` of this section's fields."""
        if self.scenarios:
            return list(self.scenarios)
        return [
            EvaluationScenario(
                name=EVALUATION_SCENARIO, episodes=self.episodes, layouts=self.layouts
            )
        ]


class PaperReference(StrictModel):
    """A paper's published numbers, shown beside the run's in the report."""

    source: str = Field("", description="Citation, e.g. 'Author 2026, Table 17'.")
    evaluation: dict[str, dict[str, float]] = Field(
        default_factory=dict,
        description="Per algorithm label: evaluation key -> value (success_rate, successes).",
    )
    stages: dict[str, dict[str, dict[str, float]]] = Field(
        default_factory=dict,
        description="Per stage, per algorithm label: metric -> value of the selected trial.",
    )


class Report(StrictModel):
    """What the report shows besides the run's own numbers (other keys are kept for it)."""

    model_config = ConfigDict(extra="allow", frozen=True, validate_default=True)

    title: str = Field("", description="Report title; default: the spec name.")
    paper: PaperReference | None = Field(None, description="Reference numbers of a paper.")


__all__ = [
    "EVALUATION_SCENARIO",
    "MAIN_STAGE",
    "Advance",
    "Budget",
    "CategoricalParam",
    "Curriculum",
    "Evaluation",
    "EvaluationScenario",
    "FixedParam",
    "IntParam",
    "LogUniformParam",
    "PaperReference",
    "PerTrialParam",
    "Pruner",
    "Report",
    "Sampler",
    "ScheduleSegment",
    "SearchParam",
    "Select",
    "Stage",
    "UniformParam",
    "stages_of",
]
