"""The plan of a study: every (algorithm, stage) unit with its budget, seeds and Optuna names.

Determinism rests on three derivations, none of which uses an Optuna trial number:

- training seed of slot ``k`` of stage ``s``: ``trial_seed(spec.seed, s, k)``, the same for
  every algorithm (matched seeds: the comparison is controlled);
- sampler seed: ``sampler_seed(spec.seed, label, s, k)``; a fresh sampler is built for every
  ask, so the sampled values depend only on the finished trials of the study;
- study name: ``"{spec.name}:{label}:{stage}"``.

``quick=True`` (``uavspec run --quick``) is a smoke-run budget, see :data:`QUICK`.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from uavspec.algos import algorithm_config
from uavspec.algos.registry import with_hyperparameter
from uavspec.envs.stages import apply_to_spec, spec_for_stage
from uavspec.spec.models import AlgorithmSpec, Spec
from uavspec.spec.study import (
    EVALUATION_SCENARIO,
    Evaluation,
    EvaluationScenario,
    Select,
    Stage,
    stages_of,
)

QUICK = {
    "budget_divisor": 10,
    "max_trials": 2,
    "max_eval_episodes": 10,
    "max_evaluation_episodes": 20,
    "max_repeat_seeds": 2,
    "max_layouts": 4,
    "max_episodes_per_layout": 5,
}
"""``--quick``: budgets (timesteps, episodes), ``eval_every`` and the switch points of a
``parameter_schedule`` divided by 10, at most 2
trials per stage, at most 10 episodes per evaluation during training, at most 20 final
evaluation episodes per scenario (at most 4 layouts x 5 episodes) and 2 repeat seeds."""

EVALUATION_SEED_OFFSET = 1
"""The final evaluation's env seed is ``spec.seed + 1`` unless ``evaluation.seed`` is set."""


def _derive(*words: int) -> int:
    """A 31-bit seed from integers (NumPy's SeedSequence hashing)."""
    return int(np.random.SeedSequence(list(words)).generate_state(1)[0] % (2**31 - 1))


def _label_word(label: str) -> int:
    return int.from_bytes(hashlib.sha256(label.encode()).digest()[:4], "little")


def trial_seed(spec_seed: int, stage_index: int, slot: int) -> int:
    """Training seed of trial slot ``slot`` of stage ``stage_index`` (every algorithm)."""
    return _derive(spec_seed, stage_index, slot)


def sampler_seed(spec_seed: int, label: str, stage_index: int, slot: int) -> int:
    """Seed of the sampler that draws the parameters of one trial slot."""
    return _derive(spec_seed, _label_word(label), stage_index, slot)


def study_name(spec_name: str, label: str, stage: str) -> str:
    return f"{spec_name}:{label}:{stage}"


def spec_hash(spec: Spec) -> str:
    """sha256 of the resolved spec as sorted JSON."""
    text = json.dumps(spec.model_dump(mode="json"), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Unit:
    """One algorithm in one stage: one Optuna study of ``trials`` slots."""

    algo: AlgorithmSpec
    stage_index: int
    stage: Stage
    spec: Spec
    study_name: str
    trials: int
    total_timesteps: int
    num_episodes: int | None
    eval_every: int
    eval_episodes: int

    @property
    def label(self) -> str:
        return self.algo.label

    @property
    def select(self) -> Select:
        """The stage's select rule for this unit's algorithm (its pinned slot resolved)."""
        return self.stage.select.for_label(self.label)

    def seed(self, spec_seed: int, slot: int) -> int:
        return trial_seed(spec_seed, self.stage_index, slot)

    def hyperparameters(self, params: dict[str, Any]) -> dict[str, Any]:
        """The algorithm entry of this unit with ``params`` (sampled or fixed) applied."""
        entry: dict[str, Any] = {
            "kind": self.algo.kind,
            "name": self.algo.name,
            **self.algo.hyperparameters,
            "total_timesteps": self.total_timesteps,
            "eval_episodes": self.eval_episodes,
        }
        if self.num_episodes is not None:
            entry["num_episodes"] = self.num_episodes
        for name, value in params.items():
            entry = with_hyperparameter(entry, name, value)
        return entry


@dataclass(frozen=True)
class PlannedScenario:
    """One evaluation scenario, resolved: its spec, episodes and fixed layouts."""

    name: str
    set: Literal["development", "final"]
    spec: Spec
    episodes: int
    layouts: int | None
    description: str
    """What results.json records as the ``scenario`` of its evaluations."""


@dataclass(frozen=True)
class Plan:
    """Every unit of a study, stage-major (stage 0 of every algorithm first)."""

    spec: Spec
    spec_hash: str
    quick: bool
    stages: tuple[Stage, ...]
    units: tuple[Unit, ...]
    evaluation: Evaluation
    evaluation_spec: Spec
    scenarios: tuple[PlannedScenario, ...] = ()

    def scenario(self, name: str) -> PlannedScenario:
        """The evaluation scenario ``name`` (KeyError if there is none)."""
        for scenario in self.scenarios:
            if scenario.name == name:
                return scenario
        raise KeyError(name)

    @property
    def headline(self) -> PlannedScenario:
        """The scenario results.json repeats as ``evaluation``: the first of the final set,
        else the first scenario."""
        finals = [s for s in self.scenarios if s.set == "final"]
        return (finals or list(self.scenarios))[0]

    @property
    def evaluation_scenario(self) -> str:
        """The evaluation scenario's name: its spec file's name, else the last stage's spec
        name and stage, ``+overrides`` when the evaluation changes it."""
        return _description(self.spec, self.stages, self.evaluation_spec)

    @property
    def labels(self) -> list[str]:
        return [a.label for a in self.spec.active_algorithms]

    def unit(self, label: str, stage_index: int) -> Unit:
        for unit in self.units:
            if unit.label == label and unit.stage_index == stage_index:
                return unit
        raise KeyError((label, stage_index))

    def previous(self, unit: Unit) -> Unit | None:
        return None if unit.stage_index == 0 else self.unit(unit.label, unit.stage_index - 1)

    def seeds(self) -> dict[str, list[int]]:
        """Training seed of every slot, per stage name."""
        out: dict[str, list[int]] = {}
        for unit in self.units:
            out[unit.stage.name] = [unit.seed(self.spec.seed, k) for k in range(unit.trials)]
        return out


def _unit(spec: Spec, algo: AlgorithmSpec, index: int, stage: Stage, quick: bool) -> Unit:
    budget = stage.budget_for(algo.label)
    config = algorithm_config(algo)
    steps = budget.total_timesteps or int(getattr(config, "total_timesteps"))  # noqa: B009
    episodes = budget.num_episodes or getattr(config, "num_episodes", None)
    trials, eval_episodes = stage.trials, stage.eval_episodes
    divisor = QUICK["budget_divisor"] if quick else 1
    steps = max(1, steps // divisor)
    episodes = None if episodes is None else max(1, int(episodes) // divisor)
    eval_every = stage.eval_every // divisor if stage.eval_every else steps // 10
    if quick:
        trials = min(trials, QUICK["max_trials"])
        eval_episodes = min(eval_episodes, QUICK["max_eval_episodes"])
        stage = _quick_schedule(stage, divisor)
    return Unit(
        algo=algo,
        stage_index=index,
        stage=stage,
        spec=spec_for_stage(spec, index) if spec.curriculum is not None else spec,
        study_name=study_name(spec.name, algo.label, stage.name),
        trials=trials,
        total_timesteps=steps,
        num_episodes=episodes,
        eval_every=max(1, eval_every),
        eval_episodes=eval_episodes,
    )


def _quick_schedule(stage: Stage, divisor: int) -> Stage:
    """The stage with its ``parameter_schedule`` switch points divided like its budget (a
    curriculum keeps its shape in a smoke run)."""
    if not stage.parameter_schedule:
        return stage
    segments = [
        segment.model_copy(
            update={
                key: max(1, value // divisor)
                for key in ("until_episode", "until_step")
                if (value := getattr(segment, key)) is not None
            }
        )
        for segment in stage.parameter_schedule
    ]
    return stage.model_copy(update={"parameter_schedule": segments})


def _quick_evaluation(evaluation: Evaluation) -> Evaluation:
    episodes = min(evaluation.episodes, QUICK["max_evaluation_episodes"])
    return evaluation.model_copy(
        update={
            "episodes": episodes,
            "num_envs": min(evaluation.envs, episodes),
            "repeat_seeds": evaluation.repeat_seeds[: QUICK["max_repeat_seeds"]],
        }
    )


def _description(spec: Spec, stages: Sequence[Stage], evaluation_spec: Spec) -> str:
    """See :attr:`Plan.evaluation_scenario`."""
    if spec.evaluation is not None and spec.evaluation.spec is not None:
        return evaluation_spec.name
    name = spec.name
    if spec.curriculum is not None:
        name += f":{stages[-1].name}"
    return name + ("+overrides" if spec.evaluation and spec.evaluation.overrides else "")


def _quick_scenario(episodes: int, layouts: int | None) -> tuple[int, int | None]:
    if layouts is None:
        return min(episodes, QUICK["max_evaluation_episodes"]), None
    per_layout = min(episodes // layouts, QUICK["max_episodes_per_layout"])
    layouts = min(layouts, QUICK["max_layouts"])
    return layouts * per_layout, layouts


def _scenario(
    cell: EvaluationScenario,
    evaluation: Evaluation,
    base: Spec,
    own: Spec | None,
    description: str,
    quick: bool,
) -> PlannedScenario:
    """``base`` is the evaluation scenario (its overrides applied); ``own`` the cell's own
    spec file, which gets the evaluation's overrides first."""
    if own is not None:
        base = apply_to_spec(own, evaluation.overrides, "evaluation.overrides")
    where = f"evaluation.scenarios.{cell.name}.overrides"
    spec = apply_to_spec(base, cell.overrides, where)
    episodes, layouts = cell.episodes or evaluation.episodes, cell.layouts
    if quick:
        episodes, layouts = _quick_scenario(episodes, layouts)
    name = cell.name if cell.name != EVALUATION_SCENARIO or evaluation.scenarios else description
    return PlannedScenario(cell.name, cell.set, spec, episodes, layouts, name)


def build_plan(
    spec: Spec,
    *,
    evaluation_base: Spec | None = None,
    scenario_bases: Mapping[str, Spec] | None = None,
    quick: bool = False,
) -> Plan:
    """The plan of ``spec``. ``evaluation_base`` is the loaded ``evaluation.spec`` file (the
    caller resolves its path); without it the evaluation starts from the last stage's spec.
    ``scenario_bases``: the loaded ``spec`` file of each evaluation scenario that names one."""
    stages = stages_of(spec.curriculum)
    units = [
        _unit(spec, algo, index, stage, quick)
        for index, stage in enumerate(stages)
        for algo in spec.active_algorithms
    ]
    evaluation = spec.evaluation or Evaluation()
    base = evaluation_base
    if base is None:
        base = spec_for_stage(spec, len(stages) - 1) if spec.curriculum else spec
    evaluation_spec = apply_to_spec(base, evaluation.overrides, "evaluation.overrides")
    description = _description(spec, stages, evaluation_spec)
    own = dict(scenario_bases or {})
    scenarios = tuple(
        _scenario(cell, evaluation, evaluation_spec, own.get(cell.name), description, quick)
        for cell in evaluation.scenario_list
    )
    if quick:
        evaluation = _quick_evaluation(evaluation)
    return Plan(
        spec=spec,
        spec_hash=spec_hash(spec),
        quick=quick,
        stages=tuple(stages),
        units=tuple(units),
        evaluation=evaluation,
        evaluation_spec=evaluation_spec,
        scenarios=scenarios,
    )
