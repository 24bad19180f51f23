"""Optuna storage and studies: one study per (algorithm, stage) in any RDB storage.

The default storage is SQLite in the run directory (``sqlite:///RUN/optuna.db``), used by one
process. With ``--storage URL`` (PostgreSQL, MySQL, or SQLite shared by several processes)
trials record a heartbeat, and a trial whose heartbeat stops (its process died) is failed by
the next worker that looks and then retried.
"""

from __future__ import annotations

import contextlib
import importlib.util
import threading
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal

import optuna
from optuna.storages import RDBStorage

from uavspec.errors import UavspecError
from uavspec.study.plan import Plan, Unit

STORAGE_FILE = "optuna.db"
HEARTBEAT_S = 10
GRACE_S = 60


def default_url(run_dir: Path) -> str:
    return f"sqlite:///{(run_dir / STORAGE_FILE).resolve()}"


def redact(url: str) -> str:
    """``url`` with any password hidden (for manifests and messages)."""
    try:
        from sqlalchemy.engine import make_url

        return make_url(url).render_as_string(hide_password=True)
    except Exception:
        return url.split("@")[-1]


def driver_url(url: str) -> str:
    """``postgresql://`` with the installed driver: SQLAlchemy 2.1 means psycopg (3) by it;
    when only psycopg2 is installed (the dev extra) ``postgresql+psycopg2://`` is used."""
    if not url.startswith(("postgresql://", "postgres://")):
        return url
    if importlib.util.find_spec("psycopg") is None and importlib.util.find_spec("psycopg2"):
        return "postgresql+psycopg2://" + url.split("://", 1)[1]
    return url


def open_storage(url: str, *, heartbeat: bool) -> RDBStorage:
    """An :class:`RDBStorage`; ``heartbeat`` turns on stale-trial detection (workers)."""
    url = driver_url(url)
    kwargs: dict[str, Any] = {}
    if url.startswith("sqlite"):
        kwargs["engine_kwargs"] = {"connect_args": {"timeout": 60}}
    if heartbeat:
        kwargs.update(heartbeat_interval=HEARTBEAT_S, grace_period=GRACE_S)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return RDBStorage(url, **kwargs)
    except Exception as error:
        raise UavspecError(f"cannot open the storage {redact(url)!r}: {error}") from None


def study_attrs(plan: Plan, unit: Unit) -> dict[str, Any]:
    """User attributes of a unit's study (shown in optuna-dashboard)."""
    return {
        "spec": plan.spec.name,
        "spec_hash": plan.spec_hash,
        "quick": plan.quick,
        "stage": unit.stage.name,
        "stage_index": unit.stage_index,
        "algorithm": unit.label,
        "kind": unit.algo.kind,
        "planned_trials": unit.trials,
        "select": unit.stage.select.model_dump(),
    }


def ensure_study(storage: RDBStorage, plan: Plan, unit: Unit) -> None:
    """Create the unit's study (or check that the stored one belongs to this plan)."""
    direction: Literal["maximize", "minimize"] = (
        "maximize" if unit.stage.select.mode == "max" else "minimize"
    )
    study = optuna.create_study(
        storage=storage, study_name=unit.study_name, direction=direction, load_if_exists=True
    )
    stored, expected = study.user_attrs, study_attrs(plan, unit)
    mismatch = [
        k
        for k in ("spec_hash", "quick", "planned_trials")
        if stored.get(k, expected[k]) != expected[k]
    ]
    if mismatch or study.direction.name.lower() != direction:
        raise UavspecError(
            f"the storage holds a study {unit.study_name!r} of a different spec or budget "
            f"({', '.join(mismatch) or 'direction'} differ); use another --out or --storage, "
            "or delete that study"
        )
    for key, value in expected.items():  # another worker may be writing them right now
        if key not in stored:
            study.set_user_attr(key, value)


def load(storage: RDBStorage, unit: Unit, **kwargs: Any) -> optuna.Study:
    return optuna.load_study(study_name=unit.study_name, storage=storage, **kwargs)


def fail_stale(storage: RDBStorage, study: optuna.Study) -> None:
    """Fail trials whose heartbeat stopped (their slots are then retried)."""
    if storage.get_heartbeat_interval() is None:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        optuna.storages.fail_stale_trials(study)


@contextlib.contextmanager
def heartbeat(storage: RDBStorage, trial_id: int) -> Iterator[None]:
    """Record the trial's heartbeat every interval while the block runs (workers only)."""
    interval = storage.get_heartbeat_interval()
    if interval is None:
        yield
        return
    stop = threading.Event()

    def beat() -> None:
        while not stop.wait(interval):
            with contextlib.suppress(Exception):
                storage.record_heartbeat(trial_id)

    storage.record_heartbeat(trial_id)
    thread = threading.Thread(target=beat, name=f"heartbeat-{trial_id}", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join(timeout=5)
