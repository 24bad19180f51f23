"""Render a run directory's report: ``report.md``, ``tables/*.tex|csv`` and ``plots/*.png``.

Every number is read from ``results.json`` and the trials' ``metrics.jsonl`` files; nothing is
typed in. Timing and resource fields, which differ between identical runs, carry a dagger.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from uavspec.report.paper import paper_table
from uavspec.report.plots import (
    plays_games,
    plot_game_curves,
    plot_learning_curves,
    plot_outcomes,
    plot_trajectories,
)
from uavspec.report.results import (
    Results,
    load_results,
    paper_values,
    report_settings,
    stage_names,
)
from uavspec.report.scenario_tables import scenario_table
from uavspec.report.scenarios import scenario_section
from uavspec.report.table import TIMING_MARK, Table, to_csv, to_latex, to_markdown
from uavspec.report.tables import (
    effectiveness_table,
    game_table,
    is_game_evaluation,
    objectives_table,
    resolved_hyperparameter_tables,
    seed_repeats_table,
    stage_tables,
    table_key,
)
from uavspec.report.transfer import transfer_table

REPORT_DIR = "report"
REPORT_FILE = "report.md"


def _write_table(table: Table, out: Path) -> str:
    """Write the LaTeX and CSV files of ``table``; return its Markdown with links to them."""
    tables = out / "tables"
    tables.mkdir(parents=True, exist_ok=True)
    (tables / f"{table.key}.tex").write_text(to_latex(table), encoding="utf-8")
    (tables / f"{table.key}.csv").write_text(to_csv(table), encoding="utf-8")
    links = f"[csv](tables/{table.key}.csv) · [tex](tables/{table.key}.tex)"
    return f"{to_markdown(table)}\n{links}\n"


def _figure(path: Path, out: Path, caption: str) -> str:
    return f"![{caption}]({path.relative_to(out).as_posix()})\n"


def _commit(run_dir: Path) -> str | None:
    """The commit the run was made at, from its manifest (``+dirty`` with local changes)."""
    manifest = run_dir / "manifest.json"
    if not manifest.is_file():
        return None
    git = json.loads(manifest.read_text(encoding="utf-8")).get("git") or {}
    if not git.get("commit"):
        return None
    return str(git["commit"])[:10] + ("+dirty" if git.get("dirty") else "")


def _header(results: Results, title: str, commit: str | None = None) -> list[str]:
    spec: dict[str, Any] = results.get("spec", {})
    timing: dict[str, Any] = results.get("timing", {})
    heading = title or f"Study report: {spec.get('name')}"
    lines = [
        f"# {heading}",
        "",
        f"- spec hash: `{spec.get('hash', '?')}`, seed {spec.get('seed', '?')}",
        f"- algorithms: {', '.join(results['algorithms'])}",
        f"- stages: {', '.join(stage_names(results))}",
    ]
    if commit:
        lines.append(f"- made at commit `{commit}`")
    if timing:
        lines.append(
            f"- started {timing.get('started')}, finished {timing.get('finished')}, "
            f"wall time {timing.get('wall_time_s', float('nan')):.1f} s {TIMING_MARK}"
        )
    lines += [
        "",
        "Every number is read from `results.json` and the trials' `metrics.jsonl`; "
        f"{TIMING_MARK} marks timing/resource fields, which differ between identical runs.",
        "",
    ]
    return lines


def _stage_sections(run_dir: Path, results: Results, out: Path) -> list[str]:
    lines: list[str] = []
    for index, name in enumerate(stage_names(results)):
        lines += [f"## Stage {index + 1}: {name}", ""]
        labels = list(results["algorithms"])
        games = [a for a in labels if plays_games(run_dir, results, a, name)]
        if len(games) < len(labels):
            figure = out / "plots" / f"{table_key('curves', f's{index + 1}', name)}.png"
            plot_learning_curves(run_dir, results, name, figure)
            lines += [_figure(figure, out, f"learning curves, stage {name}"), ""]
        if games:
            figure = out / "plots" / f"{table_key('games', f's{index + 1}', name)}.png"
            plot_game_curves(run_dir, results, name, figure)
            lines += [_figure(figure, out, f"games, stage {name}"), ""]
        for table in stage_tables(run_dir, results, name):
            lines += [_write_table(table, out), ""]
        lines += _transfer_section(results, name, out)
    return lines


def _transfer_section(results: Results, stage_name: str, out: Path) -> list[str]:
    """What the previous stage carried (step 0) and what this stage added ([] when nothing
    was carried)."""
    table = transfer_table(results, stage_name)
    if table is None:
        return []
    return ["### Transfer from the previous stage", "", _write_table(table, out), ""]


def _appendix_sections(results: Results, out: Path) -> list[str]:
    """Every resolved hyperparameter of every trial (the stage tables show the searched and
    set ones only)."""
    tables = resolved_hyperparameter_tables(results)
    if not tables:
        return []
    lines = ["## Appendix: resolved hyperparameters", ""]
    for table in tables:
        lines += [_write_table(table, out), ""]
    return lines


def _evaluation_sections(run_dir: Path, results: Results, out: Path) -> list[str]:
    lines: list[str] = []
    scenarios = scenario_table(results)
    if scenarios is not None:
        lines += ["## Evaluation scenarios", "", _write_table(scenarios, out), ""]
    games = game_table(results)
    if games is not None:
        lines += ["## Games", "", _write_table(games, out), ""]
    objectives = objectives_table(results)
    if objectives is not None:
        lines += ["## Objectives", "", _write_table(objectives, out), ""]
    table = effectiveness_table(results)
    if table is not None:
        heading = "## Evaluation" if scenarios is None else "## Headline scenario in detail"
        lines += [heading, "", _write_table(table, out), ""]
        figure = plot_outcomes(results, out / "plots" / "outcomes.png")
        lines += [_figure(figure, out, "episodes by outcome"), ""]
        for label, algo in results["algorithms"].items():
            if algo.get("evaluation") and not is_game_evaluation(algo["evaluation"]):
                path = out / "plots" / f"{table_key('trajectories', label)}.png"
                plot_trajectories(algo["evaluation"], label, path)
                lines += [_figure(path, out, f"evaluation trajectories, {label}"), ""]
    repeats = seed_repeats_table(results)
    if repeats is not None:
        lines += ["## Repeated seeds", "", _write_table(repeats, out), ""]
    paper = paper_values(run_dir)
    reference = paper_table(run_dir, results, paper) if paper else None
    if reference is not None:
        lines += ["## Paper reference", "", _write_table(reference, out), ""]
    return lines


def render_report(run_dir: Path, out: Path | None = None) -> Path:
    """Render the report of ``run_dir`` into ``out`` (default ``run_dir/report``).

    Writes ``report.md`` (its "Scenarios" section from the run's manifest, see
    :mod:`uavspec.report.scenarios`), ``tables/<key>.tex`` and ``tables/<key>.csv`` for every
    table and ``plots/*.png``; returns the path of ``report.md``. Raises
    :class:`~uavspec.errors.UavspecError` if ``results.json`` is missing or malformed.
    """
    run_dir = Path(run_dir)
    results = load_results(run_dir)
    out = Path(out) if out is not None else run_dir / REPORT_DIR
    out.mkdir(parents=True, exist_ok=True)
    title = str(report_settings(run_dir).get("title") or "")
    lines = _header(results, title, _commit(run_dir))
    lines += scenario_section(run_dir, out)
    lines += _stage_sections(run_dir, results, out)
    lines += _evaluation_sections(run_dir, results, out)
    lines += _appendix_sections(results, out)
    report = out / REPORT_FILE
    report.write_text("\n".join(lines).rstrip() + "\n", encoding="utf-8")
    return report
