"""Terminal output of a study: rich progress bars (stages, trials, steps of the current trial,
each with an ETA) and the final summary table."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

from uavspec._console import console
from uavspec.study.plan import Plan, Unit
from uavspec.study.trial import Hooks


@contextlib.contextmanager
def progress_hooks(plan: Plan, enabled: bool, done_units: int, done_trials: int) -> Iterator[Hooks]:
    """:class:`Hooks` that drive three bars; plain no-op hooks when not ``enabled`` or
    without a terminal (a redirected log gets the summary only, not a snapshot of bars)."""
    out = console()
    if not enabled or not out.is_terminal:
        yield Hooks()
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (
        TextColumn("{task.description:<34}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("eta"),
        TimeRemainingColumn(),
    )
    total_trials = sum(u.trials for u in plan.units)
    with Progress(*columns, transient=False, console=out) as bar:
        stages = bar.add_task("stages (algorithm x stage)", total=len(plan.units))
        trials = bar.add_task("trials", total=total_trials)
        seeds = plan.evaluation.repeat_seeds
        chains = None
        if seeds:
            chains = bar.add_task("repeat-seed chains", total=len(plan.labels) * len(seeds))
        steps = bar.add_task("current trial (env steps)", total=1)
        bar.update(stages, completed=done_units)
        bar.update(trials, completed=done_trials)
        finished_in: dict[tuple[str, int], int] = {}

        def started(unit: Unit, slot: int, total: int) -> None:
            name = f"{unit.stage.name}/{unit.label} slot {slot}"
            bar.reset(steps, total=total, description=name)

        def step(value: int) -> None:
            bar.update(steps, completed=value)

        def finished(unit: Unit, slot: int, state: str) -> None:
            key = (unit.label, unit.stage_index)
            finished_in[key] = finished_in.get(key, 0) + 1
            bar.advance(trials)
            if finished_in[key] >= unit.trials:
                bar.advance(stages)

        def chain_started(label: str, seed: int) -> None:
            bar.reset(steps, total=None, description=f"repeat chain {label} seed {seed}")

        def synced(units: int, trials_done: int, chains_done: int) -> None:
            bar.update(stages, completed=units)
            bar.update(trials, completed=trials_done)
            if chains is not None:
                bar.update(chains, completed=chains_done)

        yield Hooks(
            started=started,
            step=step,
            finished=finished,
            chain_started=chain_started,
            synced=synced,
        )


def _fmt(value: Any, spec: str = ".3g") -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return format(value, spec)
    return str(value)


def _interval(interval: list[float] | None) -> str:
    return "-" if interval is None else f"[{interval[0]:.2f}, {interval[1]:.2f}]"


def print_summary(results: dict[str, Any], run_dir: str) -> None:
    """Per algorithm and stage: trial states, selected slot and objective; then the final
    evaluation of every scenario (success rate with its interval) and the run folder.

    Without a terminal the tables are plain and as wide as their cells (nothing is cut)."""
    from rich.table import Table

    table = Table(title=f"uavspec run: {results['spec']['name']}")
    for column in ("algorithm", "stage", "trials (C/P/F)", "selected", "objective", "metric"):
        table.add_column(column, no_wrap=True)
    for label, algo in results["algorithms"].items():
        for stage in algo["stages"]:
            states = [t["state"] for t in stage["trials"]]
            counts = "/".join(str(states.count(s)) for s in ("COMPLETE", "PRUNED", "FAIL"))
            chosen = next((t for t in stage["trials"] if t["slot"] == stage["selected_slot"]), None)
            table.add_row(
                label,
                stage["name"],
                f"{len(states)}/{stage['planned_trials']} ({counts})",
                _fmt(stage["selected_slot"]),
                _fmt(chosen["objective"] if chosen else None),
                stage["select"]["metric"],
            )
    out = console()
    out.print(table)
    final = Table(title="final evaluation")
    for column in ("algorithm", "scenario", "set", "successes", "success rate", "95 % interval"):
        final.add_column(column, no_wrap=column != "scenario")
    for label, algo in results["algorithms"].items():
        scenarios = algo.get("scenarios") or {
            "evaluation": {
                "evaluation": algo.get("evaluation"),
                "seed_repeats": algo.get("seed_repeats"),
            }
        }
        for name, entry in scenarios.items():
            ev, repeats = entry.get("evaluation"), entry.get("seed_repeats")
            if ev:
                final.add_row(
                    label,
                    ev["scenario"],
                    ev.get("set", "final"),
                    f"{ev['successes']}/{ev['episodes']}",
                    f"{ev['success_rate']:.0%}",
                    _interval(ev["success_interval"]),
                )
            if repeats:
                final.add_row(
                    f"{label} ({len(repeats['seeds'])} seeds)",
                    name,
                    "",
                    "",
                    f"{repeats['mean']:.0%}",
                    _interval(repeats["interval"]),
                )
    out.print(final)
    out.print(f"run folder: {run_dir}  (tensorboard --logdir {run_dir}/tb)", markup=False)
