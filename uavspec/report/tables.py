"""The study's tables, built from ``results.json`` and the trials' ``metrics.jsonl`` files.

Per stage and algorithm: the hyperparameters searched or set of every trial and the mean results
of every trial (as the quadrotor paper's Tables 2-5), with every resolved hyperparameter in an
appendix; per stage with several algorithms: the selected trials side by side (Tables 6, 11,
16); then the final effectiveness table (Table 17), the repeated-seed table and, when the spec
gives them, the paper's reference numbers beside this run's. "Mean" is the mean over the
logged training steps of a trial's curve; every number comes from the run's files.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from uavspec.report.results import (
    Results,
    curve_means,
    selected_trial,
    stage_names,
    stage_of,
    trial_curves,
)
from uavspec.report.table import TIMING_MARK, TIMING_NOTE, Cell, Seconds, Table

METRIC_ROWS: tuple[tuple[str, str], ...] = (
    ("losses/policy_loss", "Policy loss"),
    ("charts/episodic_return", "Cumulative reward (mean episodic return)"),
    ("charts/success_rate", "Success rate"),
    ("losses/entropy", "Entropy (exploration)"),
    ("losses/std", "Action std (exploration)"),
    ("losses/explained_variance", "Explained variance"),
    ("losses/value_loss", "Value loss"),
    ("charts/episode_length", "Episode length (steps)"),
)
"""(metric name in metrics.jsonl, row label) of the mean-results tables, in the paper's order."""

TIMING_ROWS: tuple[tuple[str, str], ...] = (
    ("cpu_percent_mean", f"CPU utilisation (%) {TIMING_MARK}"),
    ("ram_percent_mean", f"RAM usage (%) {TIMING_MARK}"),
    ("gpu_percent_mean", f"GPU utilisation (%) {TIMING_MARK}"),
    ("sps_mean", f"Throughput (steps/s) {TIMING_MARK}"),
    ("wall_time_s", f"Compute time (min:s) {TIMING_MARK}"),
)
"""(key in a trial's ``timing``, row label)."""

BUDGET_KEYS = ("total_timesteps", "num_episodes", "max_steps", "num_envs", "num_steps")
"""Hyperparameters listed right after the searched ones (the paper's first rows)."""

MEANS_NOTE = "Means over the logged training steps of each trial's metrics.jsonl."
SEARCHED_MARK = "*"


def table_key(*parts: str) -> str:
    """A file-name-safe key: ``("s1", "open field", "PPO")`` -> ``"s1_open-field_PPO"``."""
    return "_".join(re.sub(r"[^A-Za-z0-9.-]+", "-", p).strip("-") for p in parts)


def flatten(config: Mapping[str, Any], prefix: str = "") -> dict[str, Cell]:
    """Nested hyperparameters -> ``{"actor.hidden": "[64, 64]", ...}`` of table cells."""
    flat: dict[str, Cell] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, f"{name}."))
        elif value is None:
            flat[name] = "none"
        elif isinstance(value, bool | int | float | str):
            flat[name] = value
        else:
            flat[name] = str(list(value)) if isinstance(value, tuple) else str(value)
    return flat


def _trials(stage: Mapping[str, Any]) -> list[dict[str, Any]]:
    return sorted((dict(t) for t in stage["trials"]), key=lambda t: t["slot"])


def _slot_header(trial: Mapping[str, Any], selected: int | None) -> str:
    mark = " (selected)" if trial["slot"] == selected else ""
    return f"Slot {trial['slot']}{mark}"


def _stage_title(stage: Mapping[str, Any]) -> str:
    return f"Stage {int(stage.get('index', 0)) + 1} ({stage['name']})"


def trial_means(run_dir: Path, trial: Mapping[str, Any]) -> dict[str, float]:
    """Curve means of ``trial``; its ``final_metrics`` when it has no curve (see
    :func:`has_curves`)."""
    means = curve_means(trial_curves(run_dir, trial))
    if not means:
        means = dict(trial.get("final_metrics") or {})
    return {k: float(v) for k, v in means.items() if isinstance(v, int | float)}


def has_curves(run_dir: Path, trial: Mapping[str, Any]) -> bool:
    """True if the trial's ``metrics.jsonl`` holds at least one finite value."""
    return bool(trial_curves(run_dir, trial))


def default_hyperparameters(kind: str) -> dict[str, Cell]:
    """The flattened defaults of algorithm ``kind``'s config ({} for an unknown kind)."""
    from uavspec.algos.registry import ALGORITHM_CONFIGS
    from uavspec.errors import UavspecError

    try:
        config = ALGORITHM_CONFIGS.get(kind).model_validate({"kind": kind})
    except (UavspecError, ValueError):
        return {}
    return flatten(config.model_dump(mode="json"))


def set_hyperparameters(trials: list[dict[str, Any]], flats: list[dict[str, Cell]]) -> set[str]:
    """The names the spec or the stage set: each trial's ``set_by_spec``; for results written
    before it was recorded, the names whose value differs from the config's default in some
    trial (a value set to its default is then not told from a default)."""
    names: set[str] = set()
    for trial, flat in zip(trials, flats, strict=True):
        recorded = trial.get("set_by_spec")
        if recorded is not None:
            names.update(str(n) for n in recorded)
            continue
        defaults = default_hyperparameters(str(flat.get("kind", "")))
        names.update(n for n, v in flat.items() if n not in defaults or defaults[n] != v)
    return names


def _hyperparameter_rows(
    trials: list[dict[str, Any]], flats: list[dict[str, Cell]], names: set[str] | None
) -> list[tuple[Cell, ...]]:
    """Seed, initial checkpoint, the searched parameters (marked), then the budget keys and
    the others alphabetically: those in ``names``, or every one when ``names`` is None."""
    searched = sorted({name for t in trials for name in (t.get("params") or {})})
    shown = {name for f in flats for name in f} if names is None else set(names)
    shown -= set(searched) | {"kind", "name"}
    others = [n for n in BUDGET_KEYS if n in shown] + sorted(shown - set(BUDGET_KEYS))
    rows: list[tuple[Cell, ...]] = [
        ("seed", *(str(t.get("seed")) for t in trials)),
        ("init_from", *(t.get("init_from") or "none" for t in trials)),
    ]
    for name in searched:
        values = [
            f.get(name, (t.get("params") or {}).get(name))
            for f, t in zip(flats, trials, strict=True)
        ]
        rows.append((f"{name} {SEARCHED_MARK}", *values))
    rows += [(name, *(f.get(name) for f in flats)) for name in others]
    return rows


def _others_note(trials: list[dict[str, Any]], full: bool) -> str:
    if full:
        return "the rest are fixed."
    if all(t.get("set_by_spec") is not None for t in trials):
        return "the others listed were set by the spec or the stage."
    return "the others listed differ from the algorithm's defaults."


def hyperparameter_table(label: str, stage: Mapping[str, Any], full: bool = False) -> Table:
    """Rows: seed, initial checkpoint, searched parameters (marked), then what the spec or
    the stage set (:func:`set_hyperparameters`: the budget first, then alphabetically).
    ``full``: every resolved hyperparameter instead (the report's appendix)."""
    trials = _trials(stage)
    selected = stage.get("selected_slot")
    flats = [flatten(t.get("hyperparameters") or {}) for t in trials]
    names = None if full else set_hyperparameters(trials, flats)
    key = table_key(f"s{int(stage.get('index', 0)) + 1}", stage["name"], label, "hyperparameters")
    what = "every resolved hyperparameter" if full else "hyperparameters searched or set"
    notes = [f"{SEARCHED_MARK} sampled by the stage's search; {_others_note(trials, full)}"]
    if not full:
        notes.append(f"Defaults left out: the appendix ({key}_all) lists every resolved value.")
    return Table(
        key=f"{key}_all" if full else key,
        title=f"{_stage_title(stage)}: {what} of each trial of {label}",
        header=("Parameter", *(_slot_header(t, selected) for t in trials)),
        rows=tuple(_hyperparameter_rows(trials, flats, names)),
        notes=tuple(notes),
    )


def decision_note(stage: Mapping[str, Any]) -> str | None:
    """A note when the selected slot was not decided by the select metric alone: pinned by
    ``select.slot``, by a tie-breaker, or by slot order after a tie (None otherwise)."""
    decided, rule = stage.get("decided_by"), stage.get("select") or {}
    slot = stage.get("selected_slot")
    if decided is None or decided == rule.get("metric"):
        return None
    if decided == "slot":
        return f"Slot {slot} selected as pinned by select.slot (not by the metrics)."
    if decided == "slot order":
        return f"Slot {slot} selected by slot order: every select metric and tie-breaker tied."
    return f"Slot {slot} selected by the tie-breaker {decided}: {rule.get('metric')} tied."


def _objective_label(stage: Mapping[str, Any]) -> str:
    rule = stage.get("select") or {}
    if not rule:
        return "Objective"
    return f"Objective ({rule.get('metric')}, {rule.get('mode')}, last {rule.get('last_k')})"


def _timing_cell(trial: Mapping[str, Any] | None, key: str) -> Cell:
    value = ((trial or {}).get("timing") or {}).get(key)
    if value is None:
        return None
    return Seconds(value) if key == "wall_time_s" else float(value)


def _metric_rows(
    trials: list[dict[str, Any] | None], means: list[dict[str, float]]
) -> list[tuple[Cell, ...]]:
    rows: list[tuple[Cell, ...]] = []
    for key, label in METRIC_ROWS:
        values = [m.get(key) for m in means]
        if any(v is not None for v in values):
            rows.append((label, *values))
    for key, label in TIMING_ROWS:
        rows.append((label, *(_timing_cell(t, key) for t in trials)))
    return rows


def mean_results_table(run_dir: Path, label: str, stage: Mapping[str, Any]) -> Table:
    """Rows: state, objective, the :data:`METRIC_ROWS` means a trial has, then timing."""
    trials = _trials(stage)
    selected = stage.get("selected_slot")
    means = [trial_means(run_dir, t) for t in trials]
    rows: list[tuple[Cell, ...]] = [
        ("State", *(t["state"] for t in trials)),
        (_objective_label(stage), *(t.get("objective") for t in trials)),
    ]
    rows += _metric_rows(list(trials), means)
    notes = [MEANS_NOTE, TIMING_NOTE]
    if stage.get("study_name"):
        planned = stage.get("planned_trials", len(trials))
        notes.append(
            f"Optuna study {stage['study_name']}: {len(trials)} of {planned} planned trials."
        )
    finals = [str(t["slot"]) for t in trials if not has_curves(run_dir, t)]
    if finals:
        notes.append(f"No learning curve for slot(s) {', '.join(finals)}: final metrics shown.")
    failed = [f"slot {t['slot']}: {t['fail_reason']}" for t in trials if t.get("fail_reason")]
    if failed:
        notes.append(f"Failed: {'; '.join(failed)}.")
    decision = decision_note(stage)
    if decision:
        notes.append(decision)
    return Table(
        key=table_key(f"s{int(stage.get('index', 0)) + 1}", stage["name"], label, "results"),
        title=f"{_stage_title(stage)}: mean results of each trial of {label}",
        header=("Metric", *(_slot_header(t, selected) for t in trials)),
        rows=tuple(rows),
        notes=tuple(notes),
    )


def comparison_table(run_dir: Path, results: Results, stage_name: str) -> Table:
    """The selected trial of every algorithm in one stage, side by side."""
    labels = list(results["algorithms"])
    stages = [stage_of(results["algorithms"][a], stage_name) for a in labels]
    chosen = [selected_trial(s) if s else None for s in stages]
    means = [trial_means(run_dir, t) if t else {} for t in chosen]
    first = next((s for s in stages if s), {"name": stage_name})
    rows: list[tuple[Cell, ...]] = [
        ("Selected slot", *(s.get("selected_slot") if s else None for s in stages)),
        (_objective_label(first), *(t.get("objective") if t else None for t in chosen)),
    ]
    rows += _metric_rows(chosen, means)
    decisions = [
        f"{label}: {note}"
        for label, s in zip(labels, stages, strict=True)
        if s and (note := decision_note(s))
    ]
    return Table(
        key=table_key(f"s{int(first.get('index', 0)) + 1}", stage_name, "comparison"),
        title=f"{_stage_title(first)}: comparison of the selected trials",
        header=("Metric", *labels),
        rows=tuple(rows),
        notes=(MEANS_NOTE, TIMING_NOTE, *decisions),
    )


EVALUATION_ROWS: tuple[tuple[str, str], ...] = (
    ("scenario", "Scenario"),
    ("episodes", "Attempts (episodes)"),
    ("successes", "Successes"),
    ("failures", "Failures"),
    ("success_rate", "Success rate"),
    ("interval_low", "Success rate, 95 % low"),
    ("interval_high", "Success rate, 95 % high"),
    ("interval_method", "Interval method"),
    ("crash_ground", "Failures: ground"),
    ("crash_obstacle", "Failures: obstacle"),
    ("out_of_bounds", "Failures: out of bounds"),
    ("timeout", "Failures: timeout"),
    ("mean_return", "Mean return"),
    ("mean_length", "Mean episode length (steps)"),
    ("mean_time_to_target_s", "Mean time to target (s, simulated)"),
    ("mean_path_length_m", "Mean path length (m)"),
    ("mean_action_change", "Control smoothness (mean squared action change)"),
)


def evaluation_values(evaluation: Mapping[str, Any]) -> dict[str, Cell]:
    """The effectiveness table's cells of one evaluation dict (see :data:`EVALUATION_ROWS`)."""
    outcomes = evaluation.get("outcomes") or {}
    lo, hi = (evaluation.get("success_interval") or (None, None))[:2]
    values: dict[str, Cell] = {k: evaluation.get(k) for k, _ in EVALUATION_ROWS}
    values.update({k: outcomes.get(k) for k in ("crash_ground", "crash_obstacle")})
    values.update({k: outcomes.get(k) for k in ("out_of_bounds", "timeout")})
    episodes, successes = evaluation.get("episodes"), evaluation.get("successes")
    failures = episodes - successes if episodes is not None and successes is not None else None
    method = evaluation.get("interval_method", "wilson")  # results of one scenario: Wilson
    values.update(failures=failures, interval_low=lo, interval_high=hi, interval_method=method)
    return values


def is_game_evaluation(evaluation: Mapping[str, Any] | None) -> bool:
    """Whether an evaluation dict is a game's (team wins, ties), not one agent's."""
    return bool(evaluation) and "wins" in evaluation  # type: ignore[operator]


def game_table(results: Results) -> Table | None:
    """The final games of each game algorithm's selected roles: every team's wins with its
    Wilson interval, ties, each outcome's count and each role's mean return (None if no
    algorithm plays games)."""
    labels = [
        a for a, r in results["algorithms"].items() if is_game_evaluation(r.get("evaluation"))
    ]
    if not labels:
        return None
    records = [results["algorithms"][a]["evaluation"] for a in labels]
    teams = sorted({t for r in records for t in r["wins"]})
    outcomes = sorted({o for r in records for o in r["outcomes"]})
    roles = sorted({name for r in records for name in r["returns_by_role"]})

    def share(entry: Mapping[str, Any] | None) -> Cell:
        if entry is None:
            return None
        low, high = entry["interval"]
        return f"{entry['count']} ({entry['rate']:.1%}, [{low:.3f}, {high:.3f}])"

    rows: list[tuple[Cell, ...]] = [
        ("Scenario", *(r.get("scenario") for r in records)),
        ("Games", *(r["episodes"] for r in records)),
    ]
    rows += [(f"Wins: {t}", *(share(r["wins"].get(t)) for r in records)) for t in teams]
    rows.append(("Ties", *(share(r["ties"]) for r in records)))
    rows += [(f"Outcome: {o}", *(r["outcomes"].get(o, 0) for r in records)) for o in outcomes]
    rows += [
        (f"Mean return: {name}", *(r["returns_by_role"].get(name) for r in records))
        for name in roles
    ]
    rows.append(("Mean game length (steps)", *(r.get("mean_length") for r in records)))
    return Table(
        key="games",
        title="Games of the selected roles in the evaluation scenario",
        header=("Metric", *labels),
        rows=tuple(rows),
        notes=(
            "Every role acts deterministically (learned roles: the last stage's selected "
            "trial; fixed roles: their script or checkpoint); wins and ties: count (rate, "
            "Wilson 95 % interval over the games).",
        ),
    )


def objectives_table(results: Results) -> Table | None:
    """Each objective's sum per game, mean ± std over the games, of every game algorithm in
    every evaluation scenario (one row each), for each agent whose reward is scalarised
    (``objectives_by_agent``; Källström & Heintz 2020's Table III); None without any."""
    rows: list[tuple[Cell, ...]] = []
    columns: list[tuple[str, str]] = []
    cells: list[tuple[str, str, dict[str, Any]]] = []
    for label, algo in results["algorithms"].items():
        for name, cell in (algo.get("scenarios") or {}).items():
            record = (cell or {}).get("evaluation") or {}
            by_agent = record.get("objectives_by_agent")
            if by_agent:
                cells.append((label, name, by_agent))
                for agent, objectives in by_agent.items():
                    columns += [(agent, o) for o in objectives if (agent, o) not in columns]
    if not cells:
        return None
    for label, name, by_agent in cells:
        values: list[Cell] = []
        for agent, objective in columns:
            entry = by_agent.get(agent, {}).get(objective)
            values.append(None if entry is None else f"{entry['mean']:.1f} ± {entry['std']:.1f}")
        rows.append((label, name, *values))
    return Table(
        key="objectives",
        title="Each objective's sum per game in every evaluation scenario",
        header=("Algorithm", "Scenario", *(f"{a}: {o}" for a, o in columns)),
        rows=tuple(rows),
        notes=(
            "Mean ± standard deviation over the scenario's games of each objective's sum per "
            "game, before the scalarisation's weights.",
        ),
    )


def effectiveness_table(results: Results) -> Table | None:
    """The final test of each algorithm's selected policy (None if nothing was evaluated)."""
    labels = [
        a
        for a, r in results["algorithms"].items()
        if r.get("evaluation") and not is_game_evaluation(r["evaluation"])
    ]
    if not labels:
        return None
    values = [evaluation_values(results["algorithms"][a]["evaluation"]) for a in labels]
    rows = tuple((label, *(v[key] for v in values)) for key, label in EVALUATION_ROWS)
    return Table(
        key="evaluation",
        title="Effectiveness of the selected policies in the evaluation scenario",
        header=("Metric", *labels),
        rows=rows,
        notes=(
            "Deterministic policy of the last stage's selected trial; failures by outcome.",
            "Time to target is simulated time over the successful episodes (not a timing field).",
        ),
    )


def seed_repeats_table(results: Results) -> Table | None:
    """The selected chain retrained with other seeds: success rate per seed, mean, interval."""
    rows: list[tuple[Cell, ...]] = []
    for label, algo in results["algorithms"].items():
        repeats = algo.get("seed_repeats")
        if not repeats:
            continue
        for seed, rate in zip(
            repeats.get("seeds", []), repeats.get("success_rates", []), strict=False
        ):
            rows.append((label, str(seed), rate))
        lo, hi = (repeats.get("interval") or (None, None))[:2]
        rows += [(label, "mean", repeats.get("mean")), (label, "interval low", lo)]
        rows.append((label, "interval high", hi))
    if not rows:
        return None
    return Table(
        key="seed_repeats",
        title="Repeated-seed evaluation of the selected chain",
        header=("Algorithm", "Training seed", "Success rate"),
        rows=tuple(rows),
        notes=("Each seed retrains every stage with the selected hyperparameters.",),
    )


def stage_tables(run_dir: Path, results: Results, stage_name: str) -> list[Table]:
    """One stage: hyperparameters (searched or set) and mean results per algorithm, then,
    with several algorithms in the stage, the comparison of their selected trials."""
    tables: list[Table] = []
    ran = 0
    for label, algo in results["algorithms"].items():
        stage = stage_of(algo, stage_name)
        if stage is not None:
            tables += [hyperparameter_table(label, stage)]
            tables += [mean_results_table(run_dir, label, stage)]
            ran += 1
    if ran > 1:
        tables.append(comparison_table(run_dir, results, stage_name))
    return tables


def training_tables(run_dir: Path, results: Results) -> list[Table]:
    """:func:`stage_tables` of every stage, in curriculum order."""
    return [t for name in stage_names(results) for t in stage_tables(run_dir, results, name)]


def resolved_hyperparameter_tables(results: Results) -> list[Table]:
    """Every resolved hyperparameter of every trial, per stage and algorithm (the appendix)."""
    tables: list[Table] = []
    for name in stage_names(results):
        for label, algo in results["algorithms"].items():
            stage = stage_of(algo, name)
            if stage is not None:
                tables.append(hyperparameter_table(label, stage, full=True))
    return tables
