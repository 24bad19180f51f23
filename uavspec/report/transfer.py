"""Transfer across stages: what the curriculum carried and what the stage added.

In every stage after the first, each trial evaluates the carried-over policy before it trains
(``carried_evaluation`` in results.json, step 0) on the stage's scenario, with the stage's
``eval_episodes`` and the trial's evaluation seed: the same episodes as the trial's periodic
evaluations. The table puts that step-0 evaluation of each algorithm's selected trial beside
the trial's last periodic evaluation.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from uavspec.report.results import Results, selected_trial, stage_names, stage_of
from uavspec.report.table import Cell, Table
from uavspec.report.tables import table_key


def _change(after: Any, before: Any) -> float | None:
    if isinstance(after, int | float) and isinstance(before, int | float):
        return float(after) - float(before)
    return None


def _column(trial: Mapping[str, Any], previous: str) -> dict[str, Cell]:
    carried = trial.get("carried_evaluation") or {}
    after = (trial.get("evaluations") or [{}])[-1]
    rate0, rate = carried.get("success_rate"), after.get("success_rate")
    return0, ret = carried.get("mean_return"), after.get("mean_return")
    return {
        "from": f"{previous} (selected trial)",
        "slot": trial.get("slot"),
        "rate0": rate0,
        "rate": rate,
        "rate_change": _change(rate, rate0),
        "return0": return0,
        "return": ret,
        "return_change": _change(ret, return0),
        "step": after.get("step"),
    }


ROWS: tuple[tuple[str, str], ...] = (
    ("from", "Carried from"),
    ("slot", "Selected slot"),
    ("rate0", "Success rate, carried (step 0)"),
    ("rate", "Success rate, after training"),
    ("rate_change", "Success rate, change"),
    ("return0", "Mean return, carried (step 0)"),
    ("return", "Mean return, after training"),
    ("return_change", "Mean return, change"),
    ("step", "After training: step of the last evaluation"),
)


def transfer_table(results: Results, stage_name: str) -> Table | None:
    """The carried policy at step 0 vs after training, per algorithm, for one stage (None in
    the first stage, or when no selected trial recorded a step-0 evaluation)."""
    names = stage_names(results)
    index = names.index(stage_name) if stage_name in names else 0
    if index == 0:
        return None
    columns: dict[str, dict[str, Cell]] = {}
    for label, algo in results["algorithms"].items():
        stage = stage_of(algo, stage_name)
        trial = selected_trial(stage) if stage else None
        if trial and trial.get("carried_evaluation") and trial.get("evaluations"):
            columns[label] = _column(trial, names[index - 1])
    if not columns:
        return None
    return Table(
        key=table_key(f"s{index + 1}", stage_name, "transfer"),
        title=f"Stage {index + 1} ({stage_name}): the carried policy before and after training",
        header=("Metric", *columns),
        rows=tuple((label, *(c[k] for c in columns.values())) for k, label in ROWS),
        notes=(
            "Step 0: the policy carried from the previous stage, evaluated before this stage "
            "trained, on this stage's scenario with its eval_episodes and the trial's "
            "evaluation seed (the same episodes as its periodic evaluations).",
            "After training: the selected trial's last periodic evaluation. The step-0 "
            "evaluation is kept out of the select metric's last_k window and the pruner.",
        ),
    )
