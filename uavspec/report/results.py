"""Read a run directory: ``results.json``, the per-trial ``metrics.jsonl`` curves, paper values.

The results are kept as the JSON mappings the study runner wrote (schema 1); this module only
checks the parts the reports rely on and says which file and key is wrong when one is missing.
A field is a *timing* field (it differs between identical runs) when its name ends in ``_s`` or
``_percent`` or it lives under a ``timing`` or ``perf`` key; :func:`is_timing_path` says so.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from uavspec.errors import UavspecError

RESULTS_FILE = "results.json"
MANIFEST_FILE = "manifest.json"
REPORT_EXTRA_FILE = "report_extra.json"
SCHEMA_VERSION = 1

TIMING_KEYS = frozenset({"timing", "perf"})
TIMING_SUFFIXES = ("_s", "_percent")

Results = dict[str, Any]
Curve = dict[str, list[tuple[int, float]]]
"""metric name -> [(step, value), ...] in file order (non-finite values dropped)."""


def is_timing_path(path: Sequence[str | int]) -> bool:
    """True if a value at ``path`` (keys from the root) is a timing/resource field.

    ``mean_time_to_target_s`` is simulated time but matches the rule too; callers that want it
    (the golden file) pick it by name.
    """
    names = [p for p in path if isinstance(p, str)]
    if any(p in TIMING_KEYS or p.startswith("perf/") for p in names):
        return True
    return bool(names) and names[-1].endswith(TIMING_SUFFIXES)


def _read_json(path: Path) -> Any:
    if not path.is_file():
        raise UavspecError(f"{path} does not exist")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise UavspecError(
            f"{path}:{error.lineno}:{error.colno}: invalid JSON: {error.msg}"
        ) from None


def _require(mapping: Mapping[str, Any], key: str, where: str, path: Path) -> Any:
    if not isinstance(mapping, Mapping) or key not in mapping:
        raise UavspecError(
            f"{path}: {where}{key} is missing (results.json schema {SCHEMA_VERSION})"
        )
    return mapping[key]


FLEET_KIND = "fleet_self_play"
"""``kind`` of a fleet self-play study's results (no algorithms, stages or trials)."""


def load_results(run_dir: Path) -> Results:
    """``run_dir/results.json`` checked for the keys reports use.

    Raises :class:`~uavspec.errors.UavspecError` naming the file and key when the file is
    missing, is not JSON, has another ``schema`` or lacks a key.
    """
    path = Path(run_dir) / RESULTS_FILE
    data = _read_json(path)
    schema = _require(data, "schema", "", path)
    if schema != SCHEMA_VERSION:
        raise UavspecError(f"{path}: schema must be {SCHEMA_VERSION}, but got schema={schema!r}")
    _require(_require(data, "spec", "", path), "name", "spec.", path)
    if data.get("kind") == FLEET_KIND:  # a fleet self-play study (uavspec.selfplay.study)
        for key in ("runs", "test") if "runs" in data else ("rounds", "test", "by_round"):
            _require(data, key, "", path)
        return dict(data)
    algorithms = _require(data, "algorithms", "", path)
    if not isinstance(algorithms, Mapping):
        raise UavspecError(f"{path}: algorithms must be a mapping of label -> results")
    for label, algo in algorithms.items():
        for s, stage in enumerate(_require(algo, "stages", f"algorithms.{label}.", path)):
            where = f"algorithms.{label}.stages.{s}."
            _require(stage, "name", where, path)
            for t, trial in enumerate(_require(stage, "trials", where, path)):
                for key in ("slot", "state"):
                    _require(trial, key, f"{where}trials.{t}.", path)
    return dict(data)


def _finite(value: Any) -> float | None:
    """A JSON number as float, or None for strings (NaN/inf are written as strings) and None."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    number = float(value)
    return number if math.isfinite(number) else None


def read_curves(path: Path) -> Curve:
    """A ``metrics.jsonl`` file as metric -> [(step, value)]; {} if the file does not exist."""
    curves: Curve = {}
    if not path.is_file():
        return curves
    for lineno, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as error:
            raise UavspecError(f"{path}:{lineno}: invalid JSON line: {error.msg}") from None
        step = int(row.get("step", 0))
        for name, raw in row.items():
            value = _finite(raw)
            if name != "step" and value is not None:
                curves.setdefault(name, []).append((step, value))
    return curves


def trial_curves(run_dir: Path, trial: Mapping[str, Any]) -> Curve:
    """The learning curves of ``trial`` (its ``metrics_file``, relative to ``run_dir``)."""
    name = trial.get("metrics_file")
    return read_curves(Path(run_dir) / name) if name else {}


def curve_means(curves: Curve) -> dict[str, float]:
    """Mean of every curve over its logged steps (the paper's "mean values" of a test)."""
    return {k: sum(v for _, v in pts) / len(pts) for k, pts in curves.items() if pts}


def report_settings(run_dir: Path) -> dict[str, Any]:
    """The spec's ``report`` section (``title``, ``paper``), or {} when there is none.

    Read from the resolved spec in ``manifest.json`` (``spec.report`` or
    ``resolved_spec.report``); the keys of ``run_dir/report_extra.json``, if that file exists,
    replace the manifest's (so paper numbers can be added to a finished run). ``paper`` has
    the shape (every part optional)::

        paper:
          source: "Sujecki & Frąszczak 2026, Tables 6, 11, 16, 17"
          evaluation: {ALGO_LABEL: {success_rate: 0.71, successes: 71, episodes: 100}}
          stages: {STAGE_NAME: {ALGO_LABEL: {charts/episodic_return: 3.87, objective: 0.9}}}
    """
    run_dir = Path(run_dir)
    settings: dict[str, Any] = {}
    manifest = run_dir / MANIFEST_FILE
    data = _read_json(manifest) if manifest.is_file() else {}
    for key in ("spec", "resolved_spec"):
        spec = data.get(key) if isinstance(data, Mapping) else None
        report = spec.get("report") if isinstance(spec, Mapping) else None
        if isinstance(report, Mapping):
            settings = dict(report)
            break
    extra = run_dir / REPORT_EXTRA_FILE
    if extra.is_file():
        found = _read_json(extra)
        if not isinstance(found, Mapping):
            raise UavspecError(f'{extra}: must hold a mapping such as {{"paper": {{...}}}}')
        settings.update(found)
    return settings


def paper_values(run_dir: Path) -> dict[str, Any]:
    """The ``paper`` part of :func:`report_settings` ({} when absent)."""
    paper = report_settings(run_dir).get("paper")
    return dict(paper) if isinstance(paper, Mapping) else {}


def selected_trial(stage: Mapping[str, Any]) -> dict[str, Any] | None:
    """The trial of ``stage`` whose slot is ``selected_slot`` (None if there is none)."""
    slot = stage.get("selected_slot")
    if slot is None:
        return None
    for trial in stage["trials"]:
        if trial["slot"] == slot:
            return dict(trial)
    return None


def stage_names(results: Mapping[str, Any]) -> list[str]:
    """Stage names in curriculum order (from ``stages``, else from the first algorithm)."""
    stages = results.get("stages")
    if stages:
        return [s["name"] for s in sorted(stages, key=lambda s: s["index"])]
    for algo in results["algorithms"].values():
        return [s["name"] for s in algo["stages"]]
    return []


def stage_of(algo: Mapping[str, Any], name: str) -> dict[str, Any] | None:
    """The stage entry named ``name`` of one algorithm's results."""
    for stage in algo["stages"]:
        if stage["name"] == name:
            return dict(stage)
    return None
