"""Run one trial slot of one (algorithm, stage) study: ask, claim the slot, sample, train with
periodic evaluations (pruning, advance), tell — and leave the storage consistent whatever
happens (a divergence is FAIL with its reason; Ctrl-C is FAIL ``interrupted`` and re-raised).

Each attempt trains into ``tb/<stage>/<algo>/.attempts/trial-<number>/`` and is moved to
``tb/<stage>/<algo>/slot-<k>/`` once it finished, so a lost race or a killed process never
mixes files with the slot's result.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import socket
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import optuna
from gymnasium.vector import AutoresetMode, VectorEnv
from optuna.storages import RDBStorage
from optuna.trial import TrialState

from uavspec.algos import algorithm_config, train
from uavspec.envs.factory import make_vec_env
from uavspec.envs.multi_vector import make_game_vec_env
from uavspec.errors import CompatibilityError, DivergenceError, UavspecError
from uavspec.spec._game_checks import is_game
from uavspec.spec.models import AlgorithmSpec
from uavspec.study import storage as store
from uavspec.study.objective import EpisodeWindow, EvalCallback, objective, select
from uavspec.study.plan import Plan, Unit, sampler_seed
from uavspec.study.search import (
    make_pruner,
    make_sampler,
    per_trial_values,
    sampled_names,
    suggest,
)
from uavspec.study.slots import (
    FAIL_REASON,
    INTERRUPTED,
    SLOT,
    SURPLUS,
    retry_params,
    slot_states,
)


class StudyFailed(UavspecError):
    """A stage ended with no usable trial, so its algorithm cannot go on (exit code 1)."""


def worker_id() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


@dataclass
class Hooks:
    """Progress callbacks (no-ops by default)."""

    started: Callable[[Unit, int, int], None] = lambda unit, slot, steps: None
    step: Callable[[int], None] = lambda step: None
    finished: Callable[[Unit, int, str], None] = lambda unit, slot, state: None
    chain_started: Callable[[str, int], None] = lambda label, seed: None
    chain_finished: Callable[[str, int], None] = lambda label, seed: None
    synced: Callable[[int, int, int], None] = lambda units, trials, chains: None
    """``synced(units, trials, chains)``: what every process has finished, after each scan."""


@dataclass
class Context:
    """What every trial of a run shares."""

    plan: Plan
    storage: RDBStorage
    run_dir: Path
    hooks: Hooks = field(default_factory=Hooks)
    device: str = "cpu"
    worker: str = field(default_factory=worker_id)


def clean(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become None, tuples lists."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [clean(v) for v in value]
    return value


def set_names(hyper: dict[str, Any], params: dict[str, Any]) -> list[str]:
    """The dotted names (``actor.hidden``) of the hyperparameters the spec's algorithm entry
    or the stage (budget, ``eval_episodes``) set, searched ones (``params``) left out."""
    names: list[str] = []

    def walk(mapping: dict[str, Any], prefix: str) -> None:
        for key, value in mapping.items():
            if isinstance(value, dict):
                walk(value, f"{prefix}{key}.")
            else:
                names.append(f"{prefix}{key}")

    walk({k: v for k, v in hyper.items() if k not in ("kind", "name")}, "")
    return sorted(n for n in names if n not in params)


def slot_dir(unit: Unit, slot: int) -> Path:
    """Relative folder of a finished slot."""
    return Path("tb") / unit.stage.name / unit.label / f"slot-{slot}"


def selected_checkpoint(ctx: Context, unit: Unit) -> Path:
    """Checkpoint of the selected trial of ``unit`` (its stage must be finished)."""
    study = store.load(ctx.storage, unit)
    states = slot_states(study.get_trials(deepcopy=False), unit.trials)
    best = select([s.finished for s in states if s.finished], unit.select)
    if best is None or not best.user_attrs.get("checkpoint"):
        raise StudyFailed(
            f"stage {unit.stage.name!r} of {unit.label!r}: no trial completed or was pruned, "
            "so there is no policy to carry over"
        )
    return ctx.run_dir / str(best.user_attrs["checkpoint"])


def _owner(ctx: Context, unit: Unit, slot: int, number: int) -> bool:
    """Whether trial ``number`` still holds ``slot`` (no finished or lower running claim)."""
    study = store.load(ctx.storage, unit)
    state = slot_states(study.get_trials(deepcopy=False), unit.trials)[slot]
    return state.finished is None and state.owner() == number


def _ask(ctx: Context, unit: Unit, slot: int) -> tuple[optuna.Study, optuna.Trial]:
    spec_seed = ctx.plan.spec.seed
    space = unit.stage.search_for(unit.label)
    study = store.load(ctx.storage, unit)
    state = slot_states(study.get_trials(deepcopy=False), unit.trials)[slot]
    fixed = {k: v for k, v in (retry_params(state) or {}).items() if k in sampled_names(space)}
    fixed.update(per_trial_values(space, slot))
    sampler = make_sampler(
        unit.stage.sampler, sampler_seed(spec_seed, unit.label, unit.stage_index, slot), fixed
    )
    study = store.load(ctx.storage, unit, sampler=sampler, pruner=make_pruner(unit.stage.pruner))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        trial = study.ask()
    trial.set_user_attr(SLOT, slot)
    trial.set_user_attr("worker", ctx.worker)
    return study, trial


def _fail(study: optuna.Study, trial: optuna.Trial, reason: str, **attrs: Any) -> None:
    """Record ``reason`` and tell FAIL (nothing if the trial was told already)."""
    with contextlib.suppress(optuna.exceptions.UpdateFinishedTrialError):
        for key, value in {**attrs, FAIL_REASON: reason}.items():
            trial.set_user_attr(key, clean(value))
        study.tell(trial, state=TrialState.FAIL, skip_if_finished=True)


def _jsonl(path: Path) -> list[dict[str, Any]]:
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line]


def _last_values(path: Path) -> dict[str, float]:
    last: dict[str, float] = {}
    for line in _jsonl(path):
        last.update({k: v for k, v in line.items() if k != "step" and isinstance(v, int | float)})
    return last


def _timing(perf: Path, wall: float) -> dict[str, float | None]:
    lines = _jsonl(perf)

    def mean(key: str) -> float | None:
        values = [float(x[key]) for x in lines if isinstance(x.get(key), int | float)]
        return sum(values) / len(values) if values else None

    return {
        "wall_time_s": wall,
        "cpu_percent_mean": mean("perf/cpu_percent"),
        "ram_percent_mean": mean("perf/ram_percent"),
        "gpu_percent_mean": mean("perf/gpu_percent"),
        "sps_mean": mean("perf/sps"),
    }


def _move(attempt: Path, target: Path) -> None:
    if target.exists():
        shutil.rmtree(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    os.replace(attempt, target)
    with contextlib.suppress(OSError):
        attempt.parent.rmdir()  # .attempts, once no other attempt is in it


def env_factory(unit: Unit, window_size: int | None) -> tuple[Callable[..., VectorEnv], list[Any]]:
    """``make_env(num_envs, seed)`` for the trainer; the first env (the training env) is
    wrapped in an :class:`EpisodeWindow` when the stage has an advance criterion, and it alone
    draws the stage's ``parameter_schedule`` (:mod:`uavspec.envs.schedule`)."""
    windows: list[Any] = []
    made: list[int] = []

    game = is_game(unit.spec)

    def make_env(num_envs: int, seed: int) -> Any:
        # the stage's parameter_schedule drives the training env only (the first made): the
        # evaluation envs keep the stage spec's values
        schedule = unit.stage.parameter_schedule if not made else []
        made.append(num_envs)
        if game:
            return make_game_vec_env(unit.spec, num_envs, seed=seed, schedule=schedule)
        env: VectorEnv = make_vec_env(
            unit.spec,
            num_envs,
            seed=seed,
            autoreset_mode=AutoresetMode.SAME_STEP,
            schedule=schedule,
        )
        if window_size is not None and not windows:
            env = EpisodeWindow(env, window_size)
            windows.append(env)
        return env

    return make_env, windows


def run_slot(ctx: Context, unit: Unit, slot: int) -> str | None:
    """Run slot ``slot`` of ``unit``; returns the final state name, or None if another
    process holds the slot. Raises StudyFailed, CompatibilityError, KeyboardInterrupt."""
    study, trial = _ask(ctx, unit, slot)
    with store.heartbeat(ctx.storage, trial._trial_id):
        if not _owner(ctx, unit, slot, trial.number):
            _fail(study, trial, "surplus", **{SURPLUS: True})
            return None
        try:
            return _run(ctx, unit, slot, study, trial)
        except KeyboardInterrupt:
            _fail(study, trial, INTERRUPTED)
            raise
        except CompatibilityError as error:
            _fail(study, trial, f"incompatible: {error}")
            raise
        except StudyFailed:
            _fail(study, trial, INTERRUPTED)
            raise
        except Exception as error:
            _fail(study, trial, f"error: {type(error).__name__}: {error}")
            raise


def _configure(
    ctx: Context, unit: Unit, slot: int, trial: optuna.Trial
) -> tuple[Any, int, Path | None]:
    """Sample the slot's parameters and resolve (config, seed, init_from); records them as
    user attributes. Raises UavspecError for hyperparameters the config rejects."""
    seed = unit.seed(ctx.plan.spec.seed, slot)
    params = suggest(trial, unit.stage.search_for(unit.label))
    hyper = unit.hyperparameters(params)
    trial.set_user_attr("seed", seed)
    trial.set_user_attr("params", clean(params))
    trial.set_user_attr("hyperparameters", clean(hyper))
    trial.set_user_attr("set_by_spec", set_names(hyper, params))
    config = algorithm_config(AlgorithmSpec.model_validate(hyper))
    trial.set_user_attr("hyperparameters", clean(config.model_dump(mode="json")))
    previous = ctx.plan.previous(unit)
    init_from = None
    if previous is not None and previous.stage.carry == "best":
        init_from = selected_checkpoint(ctx, previous)
        trial.set_user_attr("init_from", init_from.relative_to(ctx.run_dir).as_posix())
    return config, seed, init_from


def _run(
    ctx: Context, unit: Unit, slot: int, study: optuna.Study, trial: optuna.Trial
) -> str | None:
    try:
        config, seed, init_from = _configure(ctx, unit, slot, trial)
    except StudyFailed:
        raise
    except UavspecError as error:
        _fail(study, trial, f"invalid hyperparameters: {error}")
        ctx.hooks.finished(unit, slot, "FAIL")
        return "FAIL"
    attempt = ctx.run_dir / "tb" / unit.stage.name / unit.label / ".attempts"
    attempt = attempt / f"trial-{trial.number}"
    shutil.rmtree(attempt, ignore_errors=True)
    advance = unit.stage.advance
    make_env, windows = env_factory(unit, advance.episodes if advance else None)
    prune = unit.stage.pruner.kind != "none"
    callback = EvalCallback(
        trial, unit.stage.select, prune, advance, windows=windows, on_step=ctx.hooks.step
    )
    ctx.hooks.started(unit, slot, unit.total_timesteps)
    start = time.perf_counter()
    result, reason = None, None
    try:
        result = train(
            config,
            make_env,
            seed=seed,
            logdir=attempt,
            init_from=init_from,
            device=ctx.device,
            eval_every=unit.eval_every,
            on_eval=callback,
            eval_at_start=init_from is not None,
        )
    except DivergenceError as error:
        reason = f"diverged: {error}"
    wall = time.perf_counter() - start
    return _finish(ctx, unit, slot, study, trial, callback, attempt, wall, result, reason)


def _finish(
    ctx: Context,
    unit: Unit,
    slot: int,
    study: optuna.Study,
    trial: optuna.Trial,
    callback: EvalCallback,
    attempt: Path,
    wall: float,
    result: Any,
    reason: str | None,
) -> str | None:
    rel = slot_dir(unit, slot)
    attrs: dict[str, Any] = {
        "evaluations": callback.evaluations,
        "carried_evaluation": callback.carried,
        "tb": rel.as_posix(),
        "metrics_file": (rel / "metrics.jsonl").as_posix(),
        "timing": _timing(attempt / "perf.jsonl", wall),
        "pruned_at": callback.pruned_at,
        "advanced_at": callback.advanced_at,
    }
    value = objective(callback.evaluations, unit.stage.select)
    attrs["objective"] = value
    final = _last_values(attempt / "metrics.jsonl")
    if result is not None:
        final.update(result.final_metrics)
        attrs["checkpoint"] = (rel / "checkpoint.pt").as_posix()
    attrs["final_metrics"] = final
    if not _owner(ctx, unit, slot, trial.number):
        shutil.rmtree(attempt, ignore_errors=True)
        with contextlib.suppress(OSError):
            attempt.parent.rmdir()
        _fail(study, trial, "surplus", **{SURPLUS: True})
        return None
    _move(attempt, ctx.run_dir / rel)
    for key, item in attrs.items():
        trial.set_user_attr(key, clean(item))
    if reason is None and callback.pruned_at is None and value is None:
        seen = sorted({k for e in callback.evaluations for k in e if k != "step"})
        reason = (
            f"the select metric {unit.stage.select.metric!r} was never reported "
            f"(evaluations had: {', '.join(seen) or 'none'})"
        )
    if reason is not None:
        _fail(study, trial, reason)
        state = "FAIL"
    elif callback.pruned_at is not None:
        study.tell(trial, state=TrialState.PRUNED)
        state = "PRUNED"
    else:
        study.tell(trial, value)
        state = "COMPLETE"
    ctx.hooks.finished(unit, slot, state)
    return state
