"""The evaluation scenario set in tables: one row per scenario and algorithm, the final
held-out suite first and the development set after it, each with its interval method.

Results of one scenario (written before evaluation sets existed) read as one scenario named
``evaluation`` (:func:`scenario_results`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from uavspec.report.results import Results
from uavspec.report.table import Cell, Table
from uavspec.study.bootstrap import METHOD_TEXT

SETS = ("final", "development")


def scenario_results(algo: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Scenario name -> ``{set, episodes, layouts, evaluation, seed_repeats}`` of one
    algorithm's results (older results: their one evaluation as scenario ``evaluation``)."""
    scenarios = algo.get("scenarios")
    if isinstance(scenarios, Mapping):
        return {name: dict(entry) for name, entry in scenarios.items()}
    evaluation = algo.get("evaluation")
    return {
        "evaluation": {
            "set": "final",
            "episodes": evaluation.get("episodes") if evaluation else None,
            "layouts": None,
            "evaluation": evaluation,
            "seed_repeats": algo.get("seed_repeats"),
        }
    }


def _draws(entry: Mapping[str, Any]) -> str:
    layouts, episodes = entry.get("layouts"), entry.get("episodes")
    if layouts:
        return f"{layouts} x {int(episodes) // int(layouts)}" if episodes else f"{layouts} x ?"
    return f"{episodes} (new layout each)" if episodes else "?"


def _interval(interval: Any) -> tuple[Cell, Cell]:
    if not interval:
        return (None, None)
    return (float(interval[0]), float(interval[1]))


def _rows(label: str, name: str, entry: Mapping[str, Any]) -> list[tuple[Cell, ...]]:
    rows: list[tuple[Cell, ...]] = []
    evaluation, repeats = entry.get("evaluation"), entry.get("seed_repeats")
    head = (str(entry.get("set", "final")), name, label, _draws(entry))
    if evaluation:
        lo, hi = _interval(evaluation.get("success_interval"))
        method = str(evaluation.get("interval_method", "wilson"))
        successes = f"{evaluation.get('successes')}/{evaluation.get('episodes')}"
        rows.append((*head, "selected", successes, evaluation.get("success_rate"), lo, hi, method))
    if repeats:
        lo, hi = _interval(repeats.get("interval"))
        method = str(repeats.get("interval_method", "student_t"))
        seeds = f"{len(repeats.get('seeds', []))} seeds"
        successes = f"{repeats.get('pooled_successes')}/{repeats.get('pooled_episodes')}"
        rows.append((*head, seeds, successes, repeats.get("mean"), lo, hi, method))
    return rows


def scenario_table(results: Results) -> Table | None:
    """Every scenario of every algorithm: the selected policy's success rate and, with
    repeated seeds, their mean, each with its 95 % interval and method (None without any
    named scenario)."""
    cells = {label: scenario_results(algo) for label, algo in results["algorithms"].items()}
    if not any(set(s) - {"evaluation"} for s in cells.values()):
        return None
    rows: list[tuple[Cell, ...]] = []
    methods: list[str] = []
    for group in SETS:
        names = list(dict.fromkeys(n for s in cells.values() for n, e in s.items()
                                   if e.get("set", "final") == group))  # fmt: skip
        for name in names:
            for label, scenarios in cells.items():
                if name in scenarios:
                    rows += _rows(label, name, scenarios[name])
    for row in rows:
        if str(row[-1]) not in methods:
            methods.append(str(row[-1]))
    notes = [
        "final: the held-out suite, run once at the end; development: the set every choice "
        "made while building the study was checked on.",
        "Layouts x episodes: fixed tree layouts (each its own layout seed) x start and target "
        "draws per layout.",
        *(f"{m}: {METHOD_TEXT.get(m, m)}." for m in methods),
    ]
    return Table(
        key="evaluation_scenarios",
        title="Success rate in every evaluation scenario (95 % intervals)",
        header=(
            "Set",
            "Scenario",
            "Algorithm",
            "Layouts x episodes",
            "Policy",
            "Successes",
            "Success rate",
            "95 % low",
            "95 % high",
            "Interval method",
        ),
        rows=tuple(rows),
        notes=tuple(notes),
    )


__all__ = ["SETS", "scenario_results", "scenario_table"]
