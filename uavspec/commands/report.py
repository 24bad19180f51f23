"""``uavspec report RUN [--out DIR]``: render a run's tables and plots into RUN/report/."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report",
        help="render a run's report (Markdown, LaTeX, CSV tables and PNG plots)",
        description="Render RUN/report/: report.md with every table (hyperparameters and mean "
        "results per trial per stage, the selected trials compared, the final effectiveness "
        "table), tables/*.tex and tables/*.csv, and plots/*.png (learning curves, evaluation "
        "trajectories, outcomes). Reads RUN/results.json and the trials' metrics.jsonl.",
    )
    p.add_argument("run", help="run directory (holds results.json)")
    p.add_argument("--out", default=None, metavar="DIR", help="output folder (default RUN/report)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from uavspec.report.render import render_report

    report = render_report(Path(args.run), Path(args.out) if args.out else None)
    print(
        f"wrote {report} (tables in {report.parent / 'tables'}, plots in {report.parent / 'plots'})"
    )
    return 0
