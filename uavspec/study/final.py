"""The final test: each algorithm's selected policy of the last stage on the evaluation
scenario, and optionally the selected chain retrained with other seeds (repeated-seed
evaluation: mean success rate with a Student-t interval over seeds and a Wilson interval on
the pooled episodes)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from uavspec.algos import algorithm_config, load_policy, train
from uavspec.envs.factory import make_vec_env
from uavspec.errors import CompatibilityError
from uavspec.spec.models import AlgorithmSpec
from uavspec.study.evaluate import evaluate, wilson_interval
from uavspec.study.objective import EvalCallback
from uavspec.study.plan import EVALUATION_SEED_OFFSET, trial_seed
from uavspec.study.trial import Context, StudyFailed, env_factory, selected_checkpoint

_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042)  # fmt: skip
"""Student-t 97.5 % quantiles for 1..30 degrees of freedom."""

REPEATS_DIR = "repeats"
DONE_FILE = "done.json"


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
    mean = float(np.mean(values))
    half = t_quantile_975(n - 1) * float(np.std(values, ddof=1)) / math.sqrt(n)
    return (max(0.0, mean - half), min(1.0, mean + half))


def evaluation_seed(ctx: Context) -> int:
    seed = ctx.plan.evaluation.seed
    return ctx.plan.spec.seed + EVALUATION_SEED_OFFSET if seed is None else seed


def evaluate_checkpoint(ctx: Context, checkpoint: Path, *, trajectories: int) -> dict[str, Any]:
    """The evaluation dict (results.json schema) of one checkpoint on the evaluation scenario."""
    evaluation, spec = ctx.plan.evaluation, ctx.plan.evaluation_spec
    seed = evaluation_seed(ctx)
    policy = load_policy(checkpoint, device=ctx.device, seed=seed)
    env = make_vec_env(spec, evaluation.envs, seed=seed)
    obs_size = int(env.sim.observation_size)
    act_size = int(env.sim.action_size)
    if (obs_size, act_size) != (policy.observation_size, policy.action_size):
        raise CompatibilityError(
            f"the evaluation scenario {spec.name!r} has {obs_size} observations and {act_size} "
            f"actions, the policy {policy.observation_size} and {policy.action_size}"
        )

    def act(obs: np.ndarray) -> np.ndarray:
        return policy.act(obs, deterministic=evaluation.deterministic)

    result = evaluate(env, act, evaluation.episodes, trajectories=trajectories)
    env.close()
    out = {"scenario": ctx.plan.evaluation_scenario, **result.as_dict()}
    out["success_interval"] = list(result.success_interval)
    out.pop("returns")
    if not trajectories:
        out.pop("trajectories")
        out.pop("obstacles")
    return out


def final_evaluation(ctx: Context, label: str) -> dict[str, Any]:
    last = ctx.plan.unit(label, len(ctx.plan.stages) - 1)
    checkpoint = selected_checkpoint(ctx, last)
    return evaluate_checkpoint(ctx, checkpoint, trajectories=ctx.plan.evaluation.trajectories)


def _selected_hyperparameters(ctx: Context, label: str, stage_index: int) -> dict[str, Any]:
    from uavspec.study import storage as store
    from uavspec.study.objective import select
    from uavspec.study.slots import slot_states

    unit = ctx.plan.unit(label, stage_index)
    study = store.load(ctx.storage, unit)
    states = slot_states(study.get_trials(deepcopy=False), unit.trials)
    best = select([s.finished for s in states if s.finished], unit.stage.select)
    if best is None:
        raise StudyFailed(f"stage {unit.stage.name!r} of {label!r} has no selected trial")
    return dict(best.user_attrs["hyperparameters"])


def _retrain_chain(ctx: Context, label: str, seed: int) -> Path:
    """Train the selected configuration of every stage with ``seed`` (carry-over as in the
    study, no search, no pruning); finished stages are kept (resume)."""
    checkpoint: Path | None = None
    for index, stage in enumerate(ctx.plan.stages):
        unit = ctx.plan.unit(label, index)
        logdir = ctx.run_dir / REPEATS_DIR / f"seed-{seed}" / stage.name / label
        done = logdir / DONE_FILE
        init_from = checkpoint if index > 0 and ctx.plan.stages[index - 1].carry == "best" else None
        if not done.is_file():
            hyper = {**_selected_hyperparameters(ctx, label, index), "eval_episodes": 0}
            config = algorithm_config(AlgorithmSpec.model_validate(hyper))
            advance = stage.advance
            make_env, windows = env_factory(unit, advance.episodes if advance else None)
            callback = EvalCallback(None, stage.select, False, advance, windows=windows)
            train(
                config,
                make_env,
                seed=trial_seed(seed, index, 0),
                logdir=logdir,
                init_from=init_from,
                device=ctx.device,
                eval_every=unit.eval_every if advance else None,
                on_eval=callback if advance else None,
            )
            done.write_text(json.dumps({"seed": seed, "stage": stage.name}), encoding="utf-8")
        checkpoint = logdir / "checkpoint.pt"
    assert checkpoint is not None
    return checkpoint


def seed_repeats(ctx: Context, label: str) -> dict[str, Any] | None:
    """The repeated-seed evaluation of ``label`` (None without ``evaluation.repeat_seeds``)."""
    seeds = list(ctx.plan.evaluation.repeat_seeds)
    if not seeds:
        return None
    evaluations = [
        evaluate_checkpoint(ctx, _retrain_chain(ctx, label, seed), trajectories=0) for seed in seeds
    ]
    rates = [float(e["success_rate"]) for e in evaluations]
    successes = sum(int(e["successes"]) for e in evaluations)
    episodes = sum(int(e["episodes"]) for e in evaluations)
    interval = t_interval(rates)
    return {
        "seeds": seeds,
        "success_rates": rates,
        "mean": float(np.mean(rates)),
        "interval": list(interval) if interval is not None else None,
        "pooled_successes": successes,
        "pooled_episodes": episodes,
        "pooled_interval": list(wilson_interval(successes, episodes)),
        "evaluations": evaluations,
    }
