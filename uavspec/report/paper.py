"""Reference numbers from a paper (the spec's ``report.paper``) beside this run's numbers.

The numbers are the user's, from the spec or ``report_extra.json`` (see
:func:`uavspec.report.results.paper_values`); this module only lines them up with the run:
``evaluation.<algo>.<key>`` against the algorithm's evaluation, and
``stages.<stage>.<algo>.<metric>`` against the stage's selected trial (its curve means, its
``objective`` or a ``timing`` key).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from uavspec.report.results import Results, selected_trial, stage_of
from uavspec.report.table import Cell, Table
from uavspec.report.tables import evaluation_values, trial_means


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def _row(algo: str, what: str, paper: Any, run: Cell) -> tuple[Cell, ...]:
    p, r = _number(paper), _number(run)
    diff = r - p if p is not None and r is not None else None
    return (algo, what, paper if isinstance(paper, int | float | str) else str(paper), run, diff)


def _stage_run_value(run_dir: Path, trial: Mapping[str, Any] | None, metric: str) -> Cell:
    if trial is None:
        return None
    if metric == "objective":
        value = trial.get("objective")
    else:
        value = trial_means(run_dir, trial).get(metric)
        if value is None:
            value = (trial.get("timing") or {}).get(metric)
    return float(value) if isinstance(value, int | float) else None


def paper_table(run_dir: Path, results: Results, paper: Mapping[str, Any]) -> Table | None:
    """Rows (algorithm, what, paper, this run, this run - paper); None without paper numbers."""
    rows: list[tuple[Cell, ...]] = []
    algorithms = results["algorithms"]
    for algo, values in (paper.get("evaluation") or {}).items():
        evaluation = (algorithms.get(algo) or {}).get("evaluation") or {}
        run = evaluation_values(evaluation) if evaluation else {}
        for key, number in values.items():
            rows.append(_row(algo, f"evaluation: {key}", number, run.get(key)))
    for stage_name, per_algo in (paper.get("stages") or {}).items():
        for algo, values in per_algo.items():
            stage = stage_of(algorithms[algo], stage_name) if algo in algorithms else None
            trial = selected_trial(stage) if stage else None
            for metric, number in values.items():
                run_value = _stage_run_value(run_dir, trial, metric)
                rows.append(_row(algo, f"{stage_name}: {metric}", number, run_value))
    if not rows:
        return None
    source = paper.get("source")
    return Table(
        key="paper",
        title="Reference numbers (paper) beside this run",
        header=("Algorithm", "Quantity", "Paper", "This run", "Difference"),
        rows=tuple(rows),
        notes=(f"Paper numbers from the spec's report.paper{f': {source}' if source else ''}.",),
    )
