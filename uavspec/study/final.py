"""The final test: each algorithm's selected policy of the last stage on every evaluation
scenario (the repeated-seed test is :mod:`uavspec.study.repeats`), and the t interval over
seeds of scenarios without fixed layouts."""

from __future__ import annotations

import math
from pathlib import Path
from statistics import fmean  # exact (fsum): np.mean can vary in the last bit
from typing import Any

import numpy as np

from uavspec.algos import load_policy
from uavspec.spec.study import Evaluation
from uavspec.study.game_scenarios import evaluate_game_scenario, is_game_checkpoint
from uavspec.study.plan import EVALUATION_SEED_OFFSET, PlannedScenario
from uavspec.study.scenarios import evaluate_scenario
from uavspec.study.trial import Context, selected_checkpoint

_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042)  # fmt: skip
"""Student-t 97.5 % quantiles for 1..30 degrees of freedom."""


def t_quantile_975(df: int) -> float:
    """97.5 % quantile of Student's t with ``df`` degrees of freedom (table to 30, then the
    Cornish-Fisher expansion around z = 1.959964, error < 1e-3)."""
    if df < 1:
        raise ValueError(f"df must be >= 1, but got df={df}")
    if df <= len(_T975):
        return _T975[df - 1]
    z = 1.959964
    return z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)


def t_interval(values: list[float]) -> tuple[float, float] | None:
    """Mean ± t·s/√n (95 %), clipped to [0, 1]; None for fewer than two values."""
    n = len(values)
    if n < 2:
        return None
    mean = fmean(values)
    half = t_quantile_975(n - 1) * float(np.std(values, ddof=1)) / math.sqrt(n)
    return (max(0.0, mean - half), min(1.0, mean + half))


def evaluation_seed(ctx: Context) -> int:
    seed = ctx.plan.evaluation.seed
    return ctx.plan.spec.seed + EVALUATION_SEED_OFFSET if seed is None else seed


def scenario_envs(evaluation: Evaluation, scenario: PlannedScenario) -> int:
    """Envs stepped at once on ``scenario``: ``num_envs``, else min(its episodes, 100)."""
    return evaluation.num_envs or min(scenario.episodes, 100)


def evaluate_checkpoint(
    ctx: Context, checkpoint: Path, *, trajectories: int
) -> dict[str, dict[str, Any]]:
    """Scenario name -> evaluation dict (results.json schema) of one checkpoint on every
    evaluation scenario of the plan, in the spec's order."""
    evaluation, seed = ctx.plan.evaluation, evaluation_seed(ctx)
    out: dict[str, dict[str, Any]] = {}
    if is_game_checkpoint(checkpoint):
        return {
            scenario.name: evaluate_game_scenario(
                checkpoint,
                scenario,
                seed=seed,
                num_envs=scenario_envs(evaluation, scenario),
                device=ctx.device,
                deterministic=evaluation.deterministic,
            )
            for scenario in ctx.plan.scenarios
        }
    for scenario in ctx.plan.scenarios:
        policy = load_policy(checkpoint, device=ctx.device, seed=seed)
        out[scenario.name] = evaluate_scenario(
            policy,
            scenario,
            seed=seed,
            num_envs=scenario_envs(evaluation, scenario),
            deterministic=evaluation.deterministic,
            trajectories=trajectories,
        )
    return out


def final_evaluation(ctx: Context, label: str) -> dict[str, dict[str, Any]]:
    """Every scenario's evaluation of ``label``'s selected policy of the last stage."""
    last = ctx.plan.unit(label, len(ctx.plan.stages) - 1)
    checkpoint = selected_checkpoint(ctx, last)
    return evaluate_checkpoint(ctx, checkpoint, trajectories=ctx.plan.evaluation.trajectories)
