"""The study loop: run every planned trial slot of every (algorithm, stage), stage by stage,
from one process or many; then evaluate, write ``results.json`` and the report.

A worker repeatedly takes the first unit (stage-major: stage 0 of every algorithm first) with
a free slot whose previous stage is finished, and runs one trial. When the only work left is
running elsewhere it polls (sleeping ``poll_s``), and gives up after ``max_idle_s`` without
any trial finishing. Stage ``s + 1`` of an algorithm starts only once every slot of stage
``s`` is finished, whichever worker finished it.

Once an algorithm's last stage is finished, every process (``uavspec run``, its ``--jobs``
helpers and ``uavspec worker``) also takes its repeated-seed chains
(:mod:`uavspec.study.repeats`; claimed by files in the shared run folder), so a study's seeds
spread over the machines as its trials do.

``jobs=J`` runs J - 1 more local processes beside this one, on the same storage. Results are
identical to one process: a slot whose sampling or pruning could depend on the other trials of
its study waits until every lower slot is finished (:func:`~uavspec.study.slots.next_free_slot`),
and everything else is seeded per slot or per chain.

Resume: in single-process mode (the default SQLite storage in the run folder) every RUNNING
trial found at start was left by a killed run: it is failed as ``interrupted`` and its slot
re-run with the same parameters and seed. With ``storage=URL`` the heartbeat decides.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import shutil
import signal
import sys
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import optuna
from optuna.trial import TrialState

from uavspec.errors import Problem, SpecError, UavspecError, did_you_mean
from uavspec.spec._yaml import SourceMap
from uavspec.spec.loader import load_spec_with_source
from uavspec.study import repeats as chains
from uavspec.study import storage as store
from uavspec.study.final import final_evaluation
from uavspec.study.objective import select
from uavspec.study.plan import Plan, Unit, build_plan
from uavspec.study.progress import print_summary, progress_hooks
from uavspec.study.results import RESULTS_FILE, build_results, now, write_json, write_manifest
from uavspec.study.scenario_cells import evaluation_bases
from uavspec.study.search import sampled_names
from uavspec.study.slots import (
    FAIL_REASON,
    INTERRUPTED,
    SLOT,
    all_done,
    history_free_slots,
    next_free_slot,
    slot_states,
)
from uavspec.study.trial import Context, Hooks, StudyFailed, run_slot, worker_id


def load_plan(
    spec_file: str | Path, overrides: Mapping[str, Any] | None = None, *, quick: bool = False
) -> Plan:
    """Load ``spec_file`` and plan its study; ``evaluation.spec`` is read relative to the
    file that names it."""
    spec, info = load_spec_with_source(spec_file, overrides, overrides_origin="--set")
    base, scenario_bases = evaluation_bases(spec, info)
    if not spec.active_algorithms:
        raise UavspecError(
            "the spec has no enabled `algorithms` entry: nothing to train"
            + (" (every entry has enabled: false)" if spec.algorithms else "")
        )
    plan = build_plan(spec, evaluation_base=base, scenario_bases=scenario_bases, quick=quick)
    problems = schedule_problems(plan, info.sources)
    if problems:
        raise SpecError(problems)
    return plan


def schedule_problems(plan: Plan, sources: SourceMap) -> list[Problem]:
    """A ``parameter_schedule`` path the stage's simulator cannot draw per episode: it must be
    one of its per-env parameters (:func:`~uavspec.envs.randomise.agent_parameters`: a named
    scenario parameter ``scenario.parameters.<name>``, sensor noise and dropout, wind, airframe
    factors, fixed obstacles' sizes and yaw)."""
    from uavspec.envs.randomise import agent_parameters

    problems: list[Problem] = []
    seen: set[int] = set()
    for unit in plan.units:
        stage, index = unit.stage, unit.stage_index
        if index in seen or not stage.parameter_schedule:
            continue
        seen.add(index)
        spec = unit.spec
        supported: dict[str, None] = {}
        for i in range(len(spec.scenario.agents)):
            supported.update(dict.fromkeys(agent_parameters(spec, i)))
        for j, segment in enumerate(stage.parameter_schedule):
            if segment.path in supported:
                continue
            names = ", ".join(sorted(p for p in supported if p.startswith("scenario.parameters")))
            message = (
                f"stage {stage.name!r}: parameter_schedule cannot draw {segment.path!r} per "
                "episode; schedulable are the per-env parameters: a named scenario parameter "
                f"(scenario.parameters.<name>: {names or 'none defined'}), sensors' noise_std "
                "and dropout, scenario.wind.speed / direction_deg / gust_std, agents' "
                "mass_scale / thrust_scale, fixed obstacles' sizes and yaw_deg"
            )
            message += did_you_mean(segment.path, list(supported))
            here = ("curriculum", "stages", index, "parameter_schedule", j, "path")
            problems.append(sources.problem(here, message, at_value=True))
    return problems


def default_run_dir(plan: Plan) -> Path:
    return Path("runs") / (plan.spec.name + ("-quick" if plan.quick else ""))


@dataclass
class Scan:
    """One look at the storage: the next job, whether work runs elsewhere, failed chains."""

    job: tuple[Unit, int] | None
    waiting: bool
    failed: dict[str, str]
    finished: int
    finished_units: int = 0
    done_labels: tuple[str, ...] = ()


def scan(ctx: Context) -> Scan:
    """Find the next (unit, slot) to run (stage-major); mark finished studies' selection."""
    done: set[tuple[str, int]] = set()
    failed: dict[str, str] = {}
    waiting, finished = False, 0
    for unit in ctx.plan.units:
        previous = ctx.plan.previous(unit)
        if unit.label in failed:
            continue
        if previous is not None and (previous.label, previous.stage_index) not in done:
            continue
        study = store.load(ctx.storage, unit)
        store.fail_stale(ctx.storage, study)
        states = slot_states(study.get_trials(deepcopy=False), unit.trials)
        finished += sum(s.done for s in states)
        if all_done(states):
            done.add((unit.label, unit.stage_index))
            best = select([s.finished for s in states if s.finished], unit.select)
            if best is None:
                failed[unit.label] = (
                    f"stage {unit.stage.name!r} of {unit.label!r}: all {unit.trials} trials "
                    "failed (see fail_reason in results.json), no policy to carry on"
                )
            elif study.user_attrs.get("selected_slot") != best.user_attrs[SLOT]:
                study.set_user_attr("selected_slot", best.user_attrs[SLOT])
            continue
        slot = next_free_slot(states, _history_free(unit))
        if slot is not None:
            return Scan((unit, slot), waiting, failed, finished, len(done))
        waiting = True
    last = len(ctx.plan.stages) - 1
    labels = tuple(lb for lb in ctx.plan.labels if (lb, last) in done and lb not in failed)
    return Scan(None, waiting, failed, finished, len(done), labels)


def _history_free(unit: Unit) -> int:
    stage = unit.stage
    return history_free_slots(
        stage.sampler.kind,
        stage.sampler.n_startup_trials,
        stage.pruner.kind,
        stage.pruner.n_startup_trials,
        bool(sampled_names(stage.search_for(unit.label))),
    )


def mark_interrupted(ctx: Context) -> int:
    """Fail every RUNNING trial as interrupted (single-process resume); remove leftover
    attempt folders. Returns how many trials were failed."""
    count = 0
    for unit in ctx.plan.units:
        study = store.load(ctx.storage, unit)
        for trial in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
            ctx.storage.set_trial_user_attr(trial._trial_id, FAIL_REASON, INTERRUPTED)
            study.tell(trial.number, state=TrialState.FAIL, skip_if_finished=True)
            count += 1
        attempts = ctx.run_dir / "tb" / unit.stage.name / unit.label / ".attempts"
        shutil.rmtree(attempts, ignore_errors=True)
    return count


def _next_chain(ctx: Context, labels: tuple[str, ...]) -> tuple[str, int] | None:
    """Claim the first repeated-seed chain of a finished algorithm that nobody has taken."""
    if not ctx.plan.evaluation.repeat_seeds or not labels:
        return None
    for label, seed in chains.chains(ctx, list(labels)):
        if chains.claim(ctx, label, seed):
            return label, seed
    return None


def work(
    ctx: Context, *, poll_s: float = 2.0, max_idle_s: float = 6 * 3600, repeats: bool = False
) -> dict[str, str]:
    """Run trials until every unit is finished or blocked by a failed stage, then (with
    ``repeats``) the repeated-seed chains nobody else has claimed; returns the failed
    algorithms (label -> message)."""
    idle_since: float | None = None
    last_finished = -1
    while True:
        found = scan(ctx)
        ctx.hooks.synced(found.finished_units, found.finished, chains.finished_count(ctx))
        if found.job is not None:
            run_slot(ctx, *found.job)
            idle_since = None
            continue
        chain = _next_chain(ctx, found.done_labels) if repeats else None
        if chain is not None:
            try:
                chains.run_chain(ctx, *chain)
            finally:
                chains.release(ctx, *chain)
            continue
        if not found.waiting:
            return found.failed
        if found.finished != last_finished or idle_since is None:
            idle_since, last_finished = time.monotonic(), found.finished
        elif time.monotonic() - idle_since > max_idle_s:
            raise UavspecError(
                f"waited {max_idle_s:.0f} s for trials running elsewhere without any finishing; "
                "check the other workers (a trial without heartbeat is never failed as stale)"
            )
        time.sleep(poll_s)


def _context(
    plan: Plan, run_dir: Path, storage: str | None, hooks: Hooks, device: str
) -> tuple[Context, str]:
    run_dir.mkdir(parents=True, exist_ok=True)
    url = storage or store.default_url(run_dir)
    rdb = store.open_storage(url, heartbeat=storage is not None)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    for unit in plan.units:
        store.ensure_study(rdb, plan, unit)
    return Context(plan=plan, storage=rdb, run_dir=run_dir, hooks=hooks, device=device), url


def _progress_start(ctx: Context) -> tuple[int, int]:
    units = trials = 0
    for unit in ctx.plan.units:
        states = slot_states(store.load(ctx.storage, unit).get_trials(deepcopy=False), unit.trials)
        trials += sum(s.done for s in states)
        units += all_done(states)
    return units, trials


def run_worker(
    spec_file: str | Path,
    *,
    storage: str,
    out: str | Path | None = None,
    quick: bool = False,
    overrides: Mapping[str, Any] | None = None,
    device: str = "cpu",
    progress: bool = False,
    poll_s: float = 2.0,
    max_idle_s: float = 6 * 3600,
) -> dict[str, str]:
    """Run trials of the study in ``storage`` (shared with other workers) until none is left,
    then the repeated-seed chains nobody else has claimed.

    ``out`` is the shared run folder (checkpoints, TensorBoard, the chains' claims): the same
    path for every worker. Returns the failed chains (label -> message)."""
    plan = load_plan(spec_file, overrides, quick=quick)
    run_dir = Path(out) if out is not None else default_run_dir(plan)
    ctx, _ = _context(plan, run_dir, storage, Hooks(), device)
    units, trials = _progress_start(ctx)
    with progress_hooks(plan, progress, units, trials) as hooks:
        ctx.hooks = hooks
        return work(ctx, poll_s=poll_s, max_idle_s=max_idle_s, repeats=True)


def run_study(
    spec_file: str | Path,
    *,
    out: str | Path | None = None,
    storage: str | None = None,
    quick: bool = False,
    overrides: Mapping[str, Any] | None = None,
    device: str = "cpu",
    progress: bool = True,
    summary: bool | None = None,
    render: bool = True,
    argv: list[str] | None = None,
    poll_s: float = 2.0,
    max_idle_s: float = 6 * 3600,
    jobs: int = 1,
) -> tuple[Path, dict[str, Any]]:
    """Run (or resume) the whole study of ``spec_file`` and return (run folder, results).

    Without ``storage`` the study lives in ``RUN/optuna.db`` and this process (with its
    ``jobs - 1`` local helpers) is the only one; with an RDB URL it works as one more worker
    and waits for the others. The numbers do not depend on ``jobs``. Then it evaluates
    each algorithm's selected policy, writes ``results.json`` and ``manifest.json`` and
    renders the report (if :mod:`uavspec.report` is installed). ``progress`` shows the bars,
    ``summary`` prints the summary tables and the run folder at the end (default: with the
    bars). Raises
    :class:`~uavspec.study.trial.StudyFailed` after writing the results when a stage of some
    algorithm had no usable trial.
    """
    started, clock = now(), time.perf_counter()
    plan = load_plan(spec_file, overrides, quick=quick)
    run_dir = Path(out) if out is not None else default_run_dir(plan)
    ctx, url = _context(plan, run_dir, storage, Hooks(), device)
    session = {"started": started, "finished": None, "argv": argv, "worker": worker_id()}
    write_manifest(run_dir, plan, spec_file=str(spec_file), storage_url=url, session=session)
    if storage is None:
        mark_interrupted(ctx)
    chains.clear_claims(ctx)
    if jobs < 1:
        raise UavspecError(f"jobs must be >= 1, but got jobs={jobs}")
    units, trials = _progress_start(ctx)
    args = (str(spec_file), dict(overrides or {}), quick, str(run_dir), url, storage is not None)
    with progress_hooks(plan, progress, units, trials) as hooks, _helpers(jobs - 1, args, device):
        ctx.hooks = hooks
        failed = work(ctx, poll_s=poll_s, max_idle_s=max_idle_s, repeats=True)
    evaluations: dict[str, dict[str, dict[str, Any]] | None] = {}
    repeats: dict[str, dict[str, dict[str, Any]] | None] = {}
    for label in plan.labels:
        if label not in failed:
            evaluations[label] = final_evaluation(ctx, label)
            repeats[label] = chains.seed_repeats(ctx, label)
    finished = now()
    timing = {"started": started, "finished": finished, "wall_time_s": time.perf_counter() - clock}
    results = build_results(ctx, evaluations, repeats, timing)
    write_json(run_dir / RESULTS_FILE, results)
    session["finished"] = finished
    write_manifest(run_dir, plan, spec_file=str(spec_file), storage_url=url, session=session)
    if render:
        _render(run_dir)
    show_summary = progress if summary is None else summary
    if show_summary:
        print_summary(results, str(run_dir))
    if failed:
        raise StudyFailed("; ".join(failed.values()))
    return run_dir, results


def _helper_main(
    args: tuple[str, dict[str, Any], bool, str, str, bool], device: str, poll_s: float
) -> None:
    """One local helper of ``uavspec run --jobs``: the same work loop, without output."""
    spec_file, overrides, quick, run_dir, url, heartbeat = args
    plan = load_plan(spec_file, overrides, quick=quick)
    rdb = store.open_storage(url, heartbeat=heartbeat)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    ctx = Context(plan=plan, storage=rdb, run_dir=Path(run_dir), device=device)
    try:
        work(ctx, poll_s=poll_s, repeats=True)
    except KeyboardInterrupt:
        sys.exit(130)


@contextlib.contextmanager
def _helpers(
    count: int, args: tuple[str, dict[str, Any], bool, str, str, bool], device: str
) -> Iterator[None]:
    """Start ``count`` helper processes; on leaving, wait for them (stop them on an error)
    and raise if one failed (its traceback went to stderr)."""
    if count <= 0:
        yield
        return
    mp = multiprocessing.get_context("spawn")
    procs = [
        mp.Process(target=_helper_main, args=(args, device, 0.5), name=f"uavspec-job-{k + 2}")
        for k in range(count)
    ]
    for proc in procs:
        proc.start()
    try:
        yield
    except BaseException:
        # Ctrl-C reaches them too; a SIGTERM or an error here does not: interrupt them, so
        # that they fail their trials as interrupted, and stop any that does not exit
        for proc in procs:
            proc.join(timeout=2)
            if proc.is_alive() and proc.pid is not None:
                os.kill(proc.pid, signal.SIGINT)
            proc.join(timeout=10)
            if proc.is_alive():
                proc.terminate()
                proc.join()
        raise
    for proc in procs:
        proc.join()
    bad = [f"{p.name} (exit code {p.exitcode})" for p in procs if p.exitcode != 0]
    if bad:
        raise UavspecError(
            f"a local job of --jobs failed: {', '.join(bad)}; its error is printed above. "
            "Run the same command again to resume."
        )


def _render(run_dir: Path) -> None:
    """Render RUN/report/ when the report package is there; a failure there is a warning
    (results.json is written already; `uavspec report RUN` renders it again)."""
    try:
        from uavspec.report import render_report
    except ImportError:
        return
    try:
        render_report(run_dir)
    except Exception as error:
        print(f"uavspec: warning: the report was not rendered: {error}", file=sys.stderr)
