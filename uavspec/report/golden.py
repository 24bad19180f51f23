"""Golden files: a run's key numbers, written once from a real run and compared with later runs.

A golden file (YAML, or JSON when its name ends in ``.json``) holds, per algorithm: per stage
the selected slot and its objective, every trial's state, seed and objective; the final
evaluation's episodes, successes, success rate and interval, mean return, outcome counts and
episode statistics (games: every team's wins, the ties, each role's mean return); the
repeated-seed success rates when present; with named evaluation
scenarios, the same numbers per scenario (plus each interval's method) under ``scenarios``.
No timing field is kept.
Numbers match when ``|run - golden| <= atol + rtol * |golden|`` (NaN matches NaN); strings,
booleans and None must be equal; a key on one side only is a difference.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from uavspec import __version__
from uavspec.errors import UavspecError
from uavspec.report.results import FLEET_KIND, Results, load_results
from uavspec.spec.study import EVALUATION_SCENARIO

GOLDEN_FORMAT = 1
DEFAULT_RTOL = 1e-9
DEFAULT_ATOL = 1e-9
TOLERANCE_NOTE = (
    "The same spec, seed and platform give identical numbers, so the default tolerance is "
    "exact up to float printing; another platform (CPU, BLAS, torch build) may need a looser one."
)
EVALUATION_KEYS = (
    "episodes",
    "successes",
    "success_rate",
    "success_interval",
    "outcomes",
    "mean_return",
    "mean_length",
    "mean_time_to_target_s",
    "mean_path_length_m",
    "mean_action_change",
    "wins",
    "ties",
    "returns_by_role",
    "objectives_by_agent",
)
"""Evaluation fields kept (``mean_time_to_target_s`` is simulated time, not a timing field;
``wins``, ``ties`` and ``returns_by_role``: games only; ``objectives_by_agent``: games whose
rewards are scalarised)."""


def _stage_numbers(stage: Mapping[str, Any]) -> dict[str, Any]:
    trials = {
        str(t["slot"]): {
            "state": t["state"],
            "seed": t.get("seed"),
            "objective": t.get("objective"),
        }
        for t in sorted(stage["trials"], key=lambda t: t["slot"])
    }
    chosen = stage.get("selected_slot")
    objective = trials[str(chosen)]["objective"] if str(chosen) in trials else None
    return {"selected_slot": chosen, "selected_objective": objective, "trials": trials}


REPEAT_KEYS = ("seeds", "success_rates", "mean", "interval")


def _evaluation_numbers(
    evaluation: Mapping[str, Any] | None, repeats: Mapping[str, Any] | None, extra: tuple[str, ...]
) -> dict[str, Any]:
    entry: dict[str, Any] = {}
    if evaluation:
        entry["evaluation"] = {
            k: evaluation[k] for k in (*EVALUATION_KEYS, *extra) if k in evaluation
        }
    if repeats:
        entry["seed_repeats"] = {k: repeats[k] for k in (*REPEAT_KEYS, *extra) if k in repeats}
    return entry


def fleet_numbers(results: Results) -> dict[str, Any]:
    """A fleet self-play study's key numbers: the cloning stage's sample count and accuracy,
    the rounds' win rates and diversity k, the archive and the panel test's means."""
    if "runs" in results:  # several seeds (uavspec.selfplay.work): each run's numbers
        runs = {name: fleet_numbers(run)["fleet"] for name, run in results["runs"].items()}
        return {
            "fleet": {
                "runs": runs,
                "test": results["test"],
                "win_interval": results["win_interval"],
            }
        }
    pretrain = results.get("pretrain")
    return {
        "fleet": {
            "rounds": results["rounds"],
            "samples": results["samples"],
            "archive": list(results["archive"]),
            "pretrain": None
            if pretrain is None
            else {
                "samples": pretrain["samples"],
                "dropped": pretrain["dropped"],
                "train": pretrain["train"],
                "held_out": pretrain.get("held_out"),
                "versus_teacher": pretrain["versus_teacher"],
            },
            "by_round": results["by_round"],
            "test": results["test"],
            "test_games": results["test_games"],
            "versus_rules": results.get("versus_rules"),
        }
    }


def golden_numbers(results: Results) -> dict[str, Any]:
    """The key numbers of ``results`` (see the module docstring), keyed by algorithm label."""
    if results.get("kind") == FLEET_KIND:
        return fleet_numbers(results)
    numbers: dict[str, Any] = {}
    for label, algo in results["algorithms"].items():
        entry: dict[str, Any] = {"stages": {s["name"]: _stage_numbers(s) for s in algo["stages"]}}
        entry.update(_evaluation_numbers(algo.get("evaluation"), algo.get("seed_repeats"), ()))
        scenarios = algo.get("scenarios") or {}
        if set(scenarios) - {EVALUATION_SCENARIO}:
            entry["scenarios"] = {
                name: _evaluation_numbers(
                    cell.get("evaluation"), cell.get("seed_repeats"), ("interval_method",)
                )
                for name, cell in scenarios.items()
            }
        numbers[label] = entry
    return {"algorithms": numbers}


def make_golden(
    results: Results, *, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL
) -> dict[str, Any]:
    """The whole golden document: format, spec identity, tolerance and the numbers."""
    if not (rtol >= 0 and atol >= 0):
        raise UavspecError(f"rtol and atol must be >= 0, but got rtol={rtol}, atol={atol}")
    spec = results.get("spec", {})
    return {
        "format": GOLDEN_FORMAT,
        "generator": f"uavspec {__version__} (uavspec golden)",
        "spec": {k: spec.get(k) for k in ("name", "hash", "seed")},
        "tolerance": {"rtol": rtol, "atol": atol, "note": TOLERANCE_NOTE},
        "numbers": golden_numbers(results),
    }


def dump_golden(document: Mapping[str, Any], path: Path) -> Path:
    """Write ``document`` as JSON (``.json``) or YAML (anything else)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".json":
        text = json.dumps(document, indent=2, sort_keys=False) + "\n"
    else:
        header = "# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.\n"
        text = header + yaml.safe_dump(dict(document), sort_keys=False, allow_unicode=True)
    path.write_text(text, encoding="utf-8")
    return path


def write_golden(
    run_dir: Path, out: Path, *, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL
) -> Path:
    """Write the golden file of ``run_dir`` to ``out``."""
    return dump_golden(make_golden(load_results(Path(run_dir)), rtol=rtol, atol=atol), Path(out))


def load_golden(path: Path) -> dict[str, Any]:
    """A golden file, checked for its format and keys (:class:`UavspecError` otherwise)."""
    path = Path(path)
    if not path.is_file():
        raise UavspecError(f"golden file {path} does not exist")
    try:
        text = path.read_text(encoding="utf-8")
        data = json.loads(text) if path.suffix.lower() == ".json" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as error:
        raise UavspecError(f"golden file {path} cannot be parsed: {error}") from None
    if not isinstance(data, dict) or data.get("format") != GOLDEN_FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise UavspecError(f"{path}: format must be {GOLDEN_FORMAT}, but got format={found!r}")
    for key in ("tolerance", "numbers"):
        if not isinstance(data.get(key), dict):
            raise UavspecError(f"{path}: {key} is missing or not a mapping")
    return data


@dataclass(frozen=True)
class Difference:
    """One key whose golden and run values differ beyond the tolerance."""

    path: str
    golden: Any
    actual: Any
    reason: str


_MISSING = object()


def _flat(value: Any, prefix: str, out: dict[str, Any]) -> dict[str, Any]:
    if isinstance(value, Mapping):
        for key, item in value.items():
            _flat(item, f"{prefix}.{key}" if prefix else str(key), out)
    elif isinstance(value, list | tuple):
        for index, item in enumerate(value):
            _flat(item, f"{prefix}[{index}]", out)
    else:
        out[prefix] = value
    return out


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _differs(golden: Any, actual: Any, rtol: float, atol: float) -> str | None:
    if golden is _MISSING:
        return "not in the golden file"
    if actual is _MISSING:
        return "not in the run"
    if _number(golden) and _number(actual):
        g, a = float(golden), float(actual)
        if math.isnan(g) or math.isnan(a):
            return None if math.isnan(g) and math.isnan(a) else "NaN on one side"
        allowed = atol + rtol * abs(g)
        return None if abs(a - g) <= allowed else f"|diff| {abs(a - g):.3g} > {allowed:.3g}"
    return None if golden == actual else "not equal"


def compare(
    golden: Mapping[str, Any],
    results: Results,
    *,
    rtol: float | None = None,
    atol: float | None = None,
) -> list[Difference]:
    """Every difference between a golden document and ``results`` (the file's tolerance unless
    ``rtol``/``atol`` are given), in the golden file's key order."""
    tolerance = golden["tolerance"]
    rtol = float(tolerance.get("rtol", DEFAULT_RTOL)) if rtol is None else rtol
    atol = float(tolerance.get("atol", DEFAULT_ATOL)) if atol is None else atol
    expected = _flat(golden["numbers"], "", {})
    found = _flat(golden_numbers(results), "", {})
    differences = []
    for path in [*expected, *(p for p in found if p not in expected)]:
        g, a = expected.get(path, _MISSING), found.get(path, _MISSING)
        reason = _differs(g, a, rtol, atol)
        if reason is not None:
            shown = [None if v is _MISSING else v for v in (g, a)]
            differences.append(Difference(path, shown[0], shown[1], reason))
    return differences


def verify_run(
    run_dir: Path, golden_file: Path, *, rtol: float | None = None, atol: float | None = None
) -> tuple[list[Difference], dict[str, Any]]:
    """Load both files and :func:`compare`; also return the golden document (for its notes)."""
    golden = load_golden(Path(golden_file))
    results = load_results(Path(run_dir))
    return compare(golden, results, rtol=rtol, atol=atol), golden
