"""Warnings (not errors) about a study's search: a stage whose sampler or pruner cannot act
within the trials it has. TPE samples its first ``n_startup_trials`` trials at random, and
Optuna's median pruner prunes only once ``n_startup_trials`` trials of the stage completed
and after ``n_warmup_steps``: with fewer trials than that the study is random search and
nothing is ever pruned, whatever the spec says.
"""

from __future__ import annotations

from uavspec.algos import ALGORITHM_CONFIGS
from uavspec.errors import Problem
from uavspec.spec._yaml import KeyPath, SourceMap
from uavspec.spec.models import Spec
from uavspec.spec.study import Stage


def _sampled(stage: Stage) -> bool:
    """Whether any algorithm's search of ``stage`` has a parameter the sampler draws."""
    return any(
        p.kind not in ("fixed", "per_trial")
        for space in stage.search.values()
        for p in space.values()
    )


def _budget_steps(spec: Spec, stage: Stage) -> list[int]:
    """Each algorithm's env-step budget in ``stage`` (its config's when the stage sets none)."""
    steps = []
    for algorithm in spec.algorithms:
        budget = stage.budget_for(algorithm.label).total_timesteps
        if budget is None and algorithm.kind in ALGORITHM_CONFIGS:
            fields = ALGORITHM_CONFIGS.get(algorithm.kind).model_fields
            budget = algorithm.hyperparameters.get(
                "total_timesteps", fields["total_timesteps"].default
            )
        if isinstance(budget, int):
            steps.append(budget)
    return steps


def _stage_warnings(spec: Spec, stage: Stage, path: KeyPath, sources: SourceMap) -> list[Problem]:
    found: list[Problem] = []
    sampler, pruner = stage.sampler, stage.pruner
    if sampler.kind == "tpe" and _sampled(stage) and sampler.n_startup_trials >= stage.trials:
        message = (
            f"warning: TPE samples its first n_startup_trials={sampler.n_startup_trials} trials "
            f"at random and the stage has trials={stage.trials}: this is random search (set "
            "sampler.n_startup_trials below trials, or sampler.kind: random to say so)"
        )
        found.append(sources.problem((*path, "sampler"), message))
    if pruner.kind == "median":
        if max(pruner.n_startup_trials, 1) >= stage.trials:
            message = (
                f"warning: the median pruner needs n_startup_trials={pruner.n_startup_trials} "
                f"(at least 1) completed trials before it prunes and the stage has "
                f"trials={stage.trials}: it never prunes (set pruner.n_startup_trials below "
                "trials, or pruner.kind: none to say so)"
            )
            found.append(sources.problem((*path, "pruner"), message))
        budgets = _budget_steps(spec, stage)
        if budgets and pruner.n_warmup_steps >= max(budgets):
            message = (
                f"warning: pruner.n_warmup_steps={pruner.n_warmup_steps} is not below any "
                f"trial's budget (at most {max(budgets)} env steps): it never prunes"
            )
            found.append(sources.problem((*path, "pruner"), message))
    return found


def study_warnings(spec: Spec, sources: SourceMap) -> list[Problem]:
    """Located warnings for every curriculum stage whose sampler or pruner cannot act."""
    if spec.curriculum is None:
        return []
    found: list[Problem] = []
    for i, stage in enumerate(spec.curriculum.stages):
        found += _stage_warnings(spec, stage, ("curriculum", "stages", i), sources)
    return found
