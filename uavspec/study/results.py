"""``results.json`` (schema 1, see the report package) and ``manifest.json`` of a run.

Both are written atomically (temp file + ``os.replace``). Every results field is deterministic
for the same spec, seed and platform except those named as timing (``*_s``, ``*_percent``,
anything under ``timing``).
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import platform
import subprocess
import sys
import tempfile
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from optuna.trial import FrozenTrial

from uavspec.study import storage as store
from uavspec.study.objective import selection
from uavspec.study.plan import Plan, Unit
from uavspec.study.slots import FAIL_REASON, slot_states
from uavspec.study.trial import Context, clean

RESULTS_FILE = "results.json"
MANIFEST_FILE = "manifest.json"
SCHEMA_VERSION = 1
PACKAGES = ("uavspec", "numpy", "torch", "optuna", "gymnasium", "pydantic", "sqlalchemy")


def now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def write_json(path: Path, data: Any) -> Path:
    """Write ``data`` as indented JSON to ``path`` atomically."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(clean(data), f, indent=1, sort_keys=False, allow_nan=False)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _evaluation_entry(record: dict[str, Any]) -> dict[str, Any]:
    """One evaluation of a trial: the deterministic eval/* numbers where the stage has
    evaluation episodes, else those of the recent training episodes (charts/*)."""
    source = "eval" if any(k.startswith("eval/") for k in record) else "charts"
    return {
        "step": record["step"],
        "success_rate": record.get(f"{source}/success_rate"),
        "mean_return": record.get(f"{source}/episodic_return"),
        "mean_length": record.get(f"{source}/episode_length"),
        "source": source,
        "metrics": {k: v for k, v in record.items() if k != "step"},
    }


def trial_entry(trial: FrozenTrial) -> dict[str, Any]:
    """One trial of a stage. ``hyperparameters`` is the resolved config; ``params`` the
    searched values and ``set_by_spec`` the dotted names the spec or the stage set (the rest
    are the config's defaults). ``evaluations`` are the periodic ones (the objective is the mean
    of the select metric over their last ``last_k``); ``carried_evaluation`` is the carried
    policy evaluated at step 0 before the stage trained (None in the first stage and where
    nothing was carried). In each evaluation's ``metrics``, ``eval/*`` are its deterministic
    evaluation episodes (``eval/outcomes/<name>``: fractions of them, summing to 1) and
    ``charts/*`` the last 100 training episodes (``charts/outcomes/<name>``, likewise)."""
    a = trial.user_attrs
    carried = a.get("carried_evaluation")
    return {
        "slot": a["slot"],
        "number": trial.number,
        "state": trial.state.name,
        "fail_reason": a.get(FAIL_REASON),
        "params": a.get("params", {}),
        "hyperparameters": a.get("hyperparameters", {}),
        "set_by_spec": a.get("set_by_spec"),
        "seed": a.get("seed"),
        "init_from": a.get("init_from"),
        "objective": a.get("objective"),
        "evaluations": [_evaluation_entry(e) for e in a.get("evaluations", [])],
        "carried_evaluation": _evaluation_entry(carried) if carried else None,
        "final_metrics": a.get("final_metrics", {}),
        "checkpoint": a.get("checkpoint"),
        "tb": a.get("tb"),
        "metrics_file": a.get("metrics_file"),
        "pruned_at": a.get("pruned_at"),
        "advanced_at": a.get("advanced_at"),
        "timing": a.get("timing", {}),
    }


def stage_entry(ctx: Context, unit: Unit) -> dict[str, Any]:
    study = store.load(ctx.storage, unit)
    states = slot_states(study.get_trials(deepcopy=False), unit.trials)
    finished = [s.finished for s in states if s.finished is not None]
    chosen = selection(finished, unit.select)
    best = None if chosen is None else chosen.trial
    return {
        "name": unit.stage.name,
        "index": unit.stage_index,
        "study_name": unit.study_name,
        "planned_trials": unit.trials,
        "trials": [trial_entry(t) for t in finished],
        "selected_slot": None if best is None else best.user_attrs["slot"],
        "decided_by": None if chosen is None else chosen.decided_by,
        "select": unit.stage.select.model_dump(),
    }


def scenario_entries(
    plan: Plan,
    evaluations: dict[str, dict[str, Any]] | None,
    repeats: dict[str, dict[str, Any]] | None,
) -> dict[str, Any]:
    """Scenario name -> ``{set, episodes, layouts, evaluation, seed_repeats}`` of one
    algorithm, in the spec's order."""
    return {
        s.name: {
            "set": s.set,
            "episodes": s.episodes,
            "layouts": s.layouts,
            "evaluation": (evaluations or {}).get(s.name),
            "seed_repeats": (repeats or {}).get(s.name),
        }
        for s in plan.scenarios
    }


def build_results(
    ctx: Context,
    evaluations: dict[str, dict[str, dict[str, Any]] | None],
    repeats: dict[str, dict[str, dict[str, Any]] | None],
    timing: dict[str, Any],
) -> dict[str, Any]:
    """The results document. Per algorithm, ``scenarios`` holds every evaluation scenario;
    ``evaluation`` and ``seed_repeats`` repeat the headline scenario's (the first of the
    final set), as results of one scenario had them."""
    plan = ctx.plan
    headline = plan.headline.name
    algorithms: dict[str, Any] = {}
    for algo in plan.spec.active_algorithms:
        units = [u for u in plan.units if u.label == algo.label]
        scenarios = scenario_entries(plan, evaluations.get(algo.label), repeats.get(algo.label))
        algorithms[algo.label] = {
            "kind": algo.kind,
            "stages": [stage_entry(ctx, u) for u in units],
            "evaluation": scenarios[headline]["evaluation"],
            "seed_repeats": scenarios[headline]["seed_repeats"],
            "scenarios": scenarios,
        }
    return {
        "schema": SCHEMA_VERSION,
        "spec": {"name": plan.spec.name, "hash": plan.spec_hash, "seed": plan.spec.seed},
        "quick": plan.quick,
        "stages": [{"index": i, "name": s.name} for i, s in enumerate(plan.stages)],
        "headline_scenario": headline,
        "algorithms": algorithms,
        "timing": timing,
    }


def _git_commit() -> dict[str, Any] | None:
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": commit, "dirty": bool(dirty)}


def _versions() -> dict[str, str | None]:
    out: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def _storage_shown(run_dir: Path, url: str) -> str:
    """The storage URL without a password; the default SQLite file as the run folder was
    named (usually relative), so that a manifest does not record where the machine keeps it."""
    if url == store.default_url(run_dir):
        return f"sqlite:///{(run_dir / store.STORAGE_FILE).as_posix()}"
    return store.redact(url)


def write_manifest(
    run_dir: Path, plan: Plan, *, spec_file: str, storage_url: str, session: dict[str, Any]
) -> Path:
    """Create or update ``manifest.json``; ``session`` (started, finished, argv, worker) is
    added to its ``sessions`` list, or replaces the entry with the same ``started``."""
    path = run_dir / MANIFEST_FILE
    old: dict[str, Any] = {}
    if path.is_file():
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except json.JSONDecodeError:
            old = {}
    sessions = [s for s in old.get("sessions", []) if s.get("started") != session["started"]]
    sessions.append(session)
    manifest = {
        "spec_file": spec_file,
        "spec_hash": plan.spec_hash,
        "quick": plan.quick,
        "spec": plan.spec.model_dump(mode="json"),
        "evaluation_scenario": plan.evaluation_scenario,
        "evaluation_scenarios": {
            s.name: {"set": s.set, "episodes": s.episodes, "layouts": s.layouts}
            for s in plan.scenarios
        },
        "packages": _versions(),
        "git": _git_commit(),
        "platform": {
            "python": sys.version.split()[0],
            "system": platform.system(),
            "release": platform.release(),
            "machine": platform.machine(),
            "platform": platform.platform(),
            "cpu_count": os.cpu_count(),
        },
        "seeds": {
            "spec": plan.spec.seed,
            "trials": plan.seeds(),
            "evaluation": plan.evaluation.seed
            if plan.evaluation.seed is not None
            else plan.spec.seed + 1,
            "repeat_seeds": list(plan.evaluation.repeat_seeds),
        },
        "storage": _storage_shown(run_dir, storage_url),
        "started": old.get("started", session["started"]),
        "finished": session.get("finished"),
        "sessions": sessions,
    }
    return write_json(path, manifest)
