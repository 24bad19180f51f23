"""A fleet study's training seeds as work units of an Optuna study, shared by any workers.

With ``seeds: [0, 1, 2]`` a fleet study is one run per seed, each in ``RUN/seed-S/`` (the
whole of :func:`~uavspec.selfplay.study.run_fleet_study`: cloning, self-play rounds, tests).
The runs are the trials of one Optuna study in the storage (``sqlite:///RUN/optuna.db`` by
default, or a PostgreSQL URL shared by many machines): a worker asks a trial, takes the lowest
free seed slot (the trial's ``slot`` attribute, :mod:`uavspec.study.slots`), beats a heartbeat
while it runs, and tells the run's panel win rate. A run killed with its worker is failed as
stale by the next worker that looks, and runs again: it resumes after its last finished round
(the run folders must be shared, as for ``uavspec worker``). The seeds give the same numbers
whichever worker runs them and in whatever order. When every seed is finished,
:func:`aggregate` writes ``RUN/results.json``: each seed's summary and the means over seeds,
with an interval for the panel win rate that resamples seeds, then games.
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing
import time
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import optuna
from optuna.trial import TrialState

from uavspec.errors import UavspecError
from uavspec.report.results import FLEET_KIND, SCHEMA_VERSION
from uavspec.selfplay.archive import write_json_atomic
from uavspec.selfplay.spec import FleetStudy
from uavspec.selfplay.study import RESULTS_FILE, TEST_FILE, run_fleet_study, study_hash
from uavspec.study import storage as store
from uavspec.study.slots import (
    FAIL_REASON,
    INTERRUPTED,
    SLOT,
    SURPLUS,
    all_done,
    next_free_slot,
    slot_states,
)
from uavspec.study.trial import worker_id


def seed_folder(folder: Path, seed: int) -> Path:
    return folder / f"seed-{seed}"


def seed_study(study: FleetStudy, seed: int) -> FleetStudy:
    """The one-seed study of training seed ``seed``."""
    return study.model_copy(update={"seed": seed, "seeds": None})


def _open(study: FleetStudy, url: str) -> tuple[Any, optuna.Study]:
    storage = store.open_storage(url, heartbeat=True)
    name = f"fleet:{study.name}:{study_hash(study)}"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        shared = optuna.create_study(
            storage=storage, study_name=name, direction="maximize", load_if_exists=True
        )
    planned = shared.user_attrs.get("seeds")
    seeds = list(study.seeds or [])
    if planned is None:
        shared.set_user_attr("seeds", seeds)
    elif planned != seeds:
        raise UavspecError(
            f"the storage's study {name!r} has seeds {planned}, but the spec has {seeds}"
        )
    return storage, shared


def _fail(shared: optuna.Study, trial: optuna.Trial, reason: str, **attrs: Any) -> None:
    with contextlib.suppress(optuna.exceptions.UpdateFinishedTrialError):
        for key, value in {**attrs, FAIL_REASON: reason}.items():
            trial.set_user_attr(key, value)
        shared.tell(trial, state=TrialState.FAIL, skip_if_finished=True)


def work(
    study: FleetStudy, folder: Path, url: str, *, poll_s: float = 2.0, max_idle_s: float = 6 * 3600
) -> int:
    """Run free seeds of ``study`` until every one is finished (waiting while the last run
    elsewhere); returns how many this process ran."""
    seeds = list(study.seeds or [])
    storage, shared = _open(study, url)
    ran, idle_since = 0, time.monotonic()
    while True:
        store.fail_stale(storage, shared)
        states = slot_states(shared.get_trials(deepcopy=False), len(seeds))
        if all_done(states):
            return ran
        slot = next_free_slot(states)
        if slot is None:
            if time.monotonic() - idle_since > max_idle_s:
                raise UavspecError(
                    f"no seed finished for {max_idle_s:.0f} s while waiting for the other workers"
                )
            time.sleep(poll_s)
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            trial = shared.ask()
        trial.set_user_attr(SLOT, slot)
        trial.set_user_attr("worker", worker_id())
        with store.heartbeat(storage, trial._trial_id):
            mine = slot_states(shared.get_trials(deepcopy=False), len(seeds))[slot]
            if mine.finished is not None or mine.owner() != trial.number:
                _fail(shared, trial, "surplus", **{SURPLUS: True})
                continue
            seed = seeds[slot]
            trial.set_user_attr("seed", seed)
            try:
                summary = run_fleet_study(seed_study(study, seed), seed_folder(folder, seed))
            except KeyboardInterrupt:
                _fail(shared, trial, INTERRUPTED)
                raise
            except Exception as error:
                _fail(shared, trial, f"error: {type(error).__name__}: {error}")
                raise
            shared.tell(trial, float(summary["test"]["win"]))
        ran += 1
        idle_since = time.monotonic()


def _helper(study_json: str, folder: str, url: str) -> None:
    work(FleetStudy.model_validate_json(study_json), Path(folder), url, poll_s=0.5)


@contextlib.contextmanager
def helpers(count: int, study: FleetStudy, folder: Path, url: str) -> Iterator[None]:
    """``count`` local worker processes beside this one; on leaving, wait for them and raise
    if one failed."""
    mp = multiprocessing.get_context("spawn")
    procs = [
        mp.Process(
            target=_helper,
            args=(study.model_dump_json(), str(folder), url),
            name=f"uavspec-job-{k + 2}",
        )
        for k in range(count)
    ]
    for proc in procs:
        proc.start()
    try:
        yield
    finally:
        for proc in procs:
            proc.join()
    bad = [f"{p.name} (exit code {p.exitcode})" for p in procs if p.exitcode != 0]
    if bad:
        raise UavspecError(
            f"a local job of --jobs failed: {', '.join(bad)}; run the same command again to resume"
        )


def run_fleet_seeds(
    study: FleetStudy,
    folder: Path,
    *,
    storage: str | None = None,
    jobs: int = 1,
    poll_s: float = 2.0,
) -> dict[str, Any]:
    """Every seed of ``study`` (this process, ``jobs - 1`` local helpers and any other workers
    on ``storage``), then :func:`aggregate`."""
    if not study.seeds:
        raise UavspecError("run_fleet_seeds needs a study with seeds")
    if jobs < 1:
        raise UavspecError(f"jobs must be >= 1, but got jobs={jobs}")
    folder.mkdir(parents=True, exist_ok=True)
    url = storage or f"sqlite:///{folder / 'optuna.db'}"
    _open(study, url)  # created once before the helpers race for it
    with helpers(jobs - 1, study, folder, url):
        work(study, folder, url, poll_s=poll_s)
    return aggregate(study, folder)


def aggregate(study: FleetStudy, folder: Path) -> dict[str, Any]:
    """``RUN/results.json`` of a study of several seeds: each seed's summary, the means over
    seeds and the panel win rate's interval (seeds, then games, resampled)."""
    from uavspec.study.bootstrap import mean_interval

    seeds = list(study.seeds or [])
    runs = {
        f"seed-{s}": json.loads((seed_folder(folder, s) / RESULTS_FILE).read_text()) for s in seeds
    }
    tests = [json.loads((seed_folder(folder, s) / TEST_FILE).read_text()) for s in seeds]
    fields = list(next(iter(runs.values()))["test"])
    win, low, high = mean_interval([t["win"] for t in tests], resamples=2000, seed=0)
    summary = {
        "schema": SCHEMA_VERSION,
        "kind": FLEET_KIND,
        "spec": {"name": study.name, "hash": study_hash(study), "seed": study.seed},
        "seeds": seeds,
        "runs": runs,
        "test": {f: sum(r["test"][f] for r in runs.values()) / len(runs) for f in fields},
        "win_interval": [low, high],
        "win_mean_of_seeds": win,
    }
    write_json_atomic(folder / RESULTS_FILE, summary)
    return summary
