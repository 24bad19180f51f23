"""``uavspec verify RUN --golden FILE``: compare a run's key numbers with a golden file.

Exit codes: 0 every number within the tolerance, 1 a difference (a table of them is printed),
2 bad input (a missing or malformed run or golden file).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from uavspec.report.golden import Difference

MAX_ROWS = 200
"""Differences printed at most (the count of the rest is printed)."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "verify",
        help="compare a run with a golden file (exit 1 on a difference)",
        description="Compare the key numbers of RUN with a golden file written by `uavspec "
        "golden`. Exit 0 when every number is within the file's tolerance, 1 with a table of "
        "the differences otherwise, 2 for a missing or malformed file.",
    )
    p.add_argument("run", help="run directory (holds results.json)")
    p.add_argument("--golden", required=True, metavar="FILE", help="golden file")
    p.add_argument("--rtol", type=float, default=None, help="override the file's rtol")
    p.add_argument("--atol", type=float, default=None, help="override the file's atol")
    p.set_defaults(func=run)


def _shown(value: Any) -> str:
    return "(absent)" if value is None else repr(value)


def print_differences(differences: Sequence[Difference], title: str) -> None:
    """A rich table: key path, golden value, run value, why they differ."""
    from rich.table import Table

    from uavspec._console import console as plain_or_terminal

    table = Table(title=title, show_header=True, header_style="bold")
    table.add_column("key", no_wrap=True)
    for name in ("golden", "run", "why"):
        table.add_column(name, overflow="fold")
    for diff in differences[:MAX_ROWS]:
        table.add_row(diff.path, _shown(diff.golden), _shown(diff.actual), diff.reason)
    longest = max((len(d.path) for d in differences), default=0)
    console = plain_or_terminal()
    if console.is_terminal:
        console.width = max(console.width, longest + 90)
    console.print(table)
    if len(differences) > MAX_ROWS:
        console.print(f"... and {len(differences) - MAX_ROWS} more")


def run(args: argparse.Namespace) -> int:
    from uavspec.report.golden import verify_run
    from uavspec.report.results import load_results

    differences, golden = verify_run(
        Path(args.run), Path(args.golden), rtol=args.rtol, atol=args.atol
    )
    tolerance = golden["tolerance"]
    rtol = tolerance.get("rtol") if args.rtol is None else args.rtol
    atol = tolerance.get("atol") if args.atol is None else args.atol
    golden_hash = (golden.get("spec") or {}).get("hash")
    run_hash = load_results(Path(args.run)).get("spec", {}).get("hash")
    if golden_hash and run_hash and golden_hash != run_hash:
        print(f"note: the run's spec hash {run_hash} differs from the golden's {golden_hash}")
    if not differences:
        print(f"{args.run} matches {args.golden} (rtol {rtol:g}, atol {atol:g})")
        return 0
    print_differences(
        differences,
        f"{len(differences)} difference(s) beyond rtol {rtol:g}, atol {atol:g}: "
        f"{args.run} vs {args.golden}",
    )
    return 1
