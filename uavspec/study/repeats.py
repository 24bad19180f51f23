"""The repeated-seed test: each algorithm's selected chain (the selected hyperparameters of
every stage, carried over as in the study) retrained from scratch with other seeds, each
result evaluated on every evaluation scenario; reported per scenario as the mean success rate
with an interval over seeds: the two-level bootstrap (seeds, then layouts within each seed) for
scenarios with fixed layouts, else a Student-t interval over the seeds' rates beside a Wilson
interval on the pooled (independent) episodes.

A chain ``(algorithm, seed)`` is one job, run by whichever local process of ``uavspec run``
claims it first: the claim is the file ``repeats/seed-S/ALGO.claim``, created exclusively.
Each finished stage leaves ``done.json`` and the evaluated chain ``ALGO.evaluation.json``
(``{"scenarios": {NAME: evaluation}}``), so a
killed run resumes where it was (``uavspec run`` removes the claims it finds at start).
"""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path
from statistics import fmean  # exact (fsum): np.mean can vary in the last bit
from typing import Any

from uavspec.algos import algorithm_config, train
from uavspec.spec.models import AlgorithmSpec
from uavspec.study import storage as store
from uavspec.study.bootstrap import SEED_LAYOUT_METHOD, seed_layout_interval
from uavspec.study.evaluate import wilson_interval
from uavspec.study.final import evaluate_checkpoint, t_interval
from uavspec.study.objective import EvalCallback, select
from uavspec.study.plan import trial_seed
from uavspec.study.slots import slot_states
from uavspec.study.trial import Context, StudyFailed, env_factory

REPEATS_DIR = "repeats"
DONE_FILE = "done.json"
EVALUATION_FILE = "evaluation.json"  # repeats/seed-S/ALGO.evaluation.json
CLAIM_SUFFIX = ".claim"


def chain_dir(ctx: Context, seed: int) -> Path:
    """``repeats/seed-S/``: every algorithm's chain of one seed."""
    return ctx.run_dir / REPEATS_DIR / f"seed-{seed}"


def _evaluation_file(ctx: Context, label: str, seed: int) -> Path:
    return chain_dir(ctx, seed) / f"{label}.{EVALUATION_FILE}"


def _claim_file(ctx: Context, label: str, seed: int) -> Path:
    return chain_dir(ctx, seed) / f"{label}{CLAIM_SUFFIX}"


def chains(ctx: Context, labels: list[str]) -> list[tuple[str, int]]:
    """Every (algorithm, seed) chain of ``labels``, the costliest algorithm first (the summed
    mean wall time of its stages' trials), so that parallel processes end close together."""
    seeds = list(ctx.plan.evaluation.repeat_seeds)

    def cost(label: str) -> float:
        total = 0.0
        for unit in ctx.plan.units:
            if unit.label != label:
                continue
            trials = store.load(ctx.storage, unit).get_trials(deepcopy=False)
            walls = [t.user_attrs.get("timing", {}).get("wall_time_s") or 0.0 for t in trials]
            total += sum(walls) / max(len(walls), 1)
        return total

    return [(label, seed) for label in sorted(labels, key=cost, reverse=True) for seed in seeds]


def _read_evaluations(path: Path) -> dict[str, dict[str, Any]] | None:
    """The scenarios of a chain's evaluation file; None if absent or of the one-scenario
    format of earlier versions (the chain is evaluated again)."""
    if not path.is_file():
        return None
    data = json.loads(path.read_text(encoding="utf-8"))
    scenarios = data.get("scenarios") if isinstance(data, dict) else None
    return dict(scenarios) if isinstance(scenarios, dict) else None


def finished(ctx: Context, label: str, seed: int) -> bool:
    return _read_evaluations(_evaluation_file(ctx, label, seed)) is not None


def finished_count(ctx: Context) -> int:
    return len(list((ctx.run_dir / REPEATS_DIR).glob(f"seed-*/*.{EVALUATION_FILE}")))


def claim(ctx: Context, label: str, seed: int) -> bool:
    """Take the chain for this process; False if it is finished or another process has it."""
    if finished(ctx, label, seed):
        return False
    path = _claim_file(ctx, label, seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    with os.fdopen(fd, "w") as f:
        f.write(ctx.worker)
    if finished(ctx, label, seed):  # another process finished it between the two looks
        release(ctx, label, seed)
        return False
    return True


def release(ctx: Context, label: str, seed: int) -> None:
    with contextlib.suppress(FileNotFoundError):
        _claim_file(ctx, label, seed).unlink()


def clear_claims(ctx: Context) -> int:
    """Remove every claim (left by a killed run); returns how many there were."""
    claims = list((ctx.run_dir / REPEATS_DIR).glob(f"seed-*/*{CLAIM_SUFFIX}"))
    for path in claims:
        path.unlink(missing_ok=True)
    return len(claims)


def _selected_hyperparameters(ctx: Context, label: str, stage_index: int) -> dict[str, Any]:
    unit = ctx.plan.unit(label, stage_index)
    study = store.load(ctx.storage, unit)
    states = slot_states(study.get_trials(deepcopy=False), unit.trials)
    best = select([s.finished for s in states if s.finished], unit.select)
    if best is None:
        raise StudyFailed(f"stage {unit.stage.name!r} of {label!r} has no selected trial")
    return dict(best.user_attrs["hyperparameters"])


def _retrain_chain(ctx: Context, label: str, seed: int) -> Path:
    """Train the selected configuration of every stage with ``seed`` (carry-over as in the
    study, no search, no pruning); finished stages are kept (resume)."""
    checkpoint: Path | None = None
    for index, stage in enumerate(ctx.plan.stages):
        unit = ctx.plan.unit(label, index)
        logdir = chain_dir(ctx, seed) / stage.name / label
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


def run_chain(ctx: Context, label: str, seed: int) -> dict[str, dict[str, Any]]:
    """Retrain (or resume) one chain and evaluate it on every scenario (scenario name ->
    evaluation); the evaluations are kept on disk."""
    path = _evaluation_file(ctx, label, seed)
    kept = _read_evaluations(path)
    if kept is not None and set(kept) == {s.name for s in ctx.plan.scenarios}:
        return kept
    ctx.hooks.chain_started(label, seed)
    evaluations = evaluate_checkpoint(ctx, _retrain_chain(ctx, label, seed), trajectories=0)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps({"scenarios": evaluations}), encoding="utf-8")
    os.replace(tmp, path)
    ctx.hooks.chain_finished(label, seed)
    return evaluations


def summarise_seeds(seeds: list[int], evaluations: list[dict[str, Any]]) -> dict[str, Any]:
    """The repeated-seed summary of one scenario: ``evaluations[k]`` is seed ``seeds[k]``'s."""
    rates = [float(e["success_rate"]) for e in evaluations]
    successes = sum(int(e["successes"]) for e in evaluations)
    episodes = sum(int(e["episodes"]) for e in evaluations)
    summary: dict[str, Any] = {"seeds": seeds, "success_rates": rates, "mean": fmean(rates)}
    if all(e.get("per_layout") for e in evaluations):
        per_seed = [
            ([x["successes"] for x in e["per_layout"]], [x["episodes"] for x in e["per_layout"]])
            for e in evaluations
        ]
        interval = seed_layout_interval(per_seed)
        pooled = None  # the episodes share layouts: no binomial interval over them
        method = SEED_LAYOUT_METHOD
    else:
        interval = t_interval(rates)
        pooled = list(wilson_interval(successes, episodes))
        method = "student_t"
    summary.update(
        interval=list(interval) if interval is not None else None,
        interval_method=method,
        pooled_successes=successes,
        pooled_episodes=episodes,
        pooled_interval=pooled,
        evaluations=evaluations,
    )
    return summary


def seed_repeats(ctx: Context, label: str) -> dict[str, dict[str, Any]] | None:
    """Scenario name -> the repeated-seed evaluation of ``label`` on it (None without
    ``evaluation.repeat_seeds``); chains not run yet are run here."""
    seeds = list(ctx.plan.evaluation.repeat_seeds)
    if not seeds:
        return None
    chains = [run_chain(ctx, label, seed) for seed in seeds]
    return {
        scenario.name: summarise_seeds(seeds, [chain[scenario.name] for chain in chains])
        for scenario in ctx.plan.scenarios
    }
