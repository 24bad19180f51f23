"""``uavspec golden RUN --out FILE``: write a run's key numbers as a golden file.

A golden file is generated from a real run, never typed by hand; ``uavspec verify`` compares a
later run with it. ``.json`` gives JSON, any other name YAML.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from uavspec.report.golden import DEFAULT_ATOL, DEFAULT_RTOL


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "golden",
        help="write a run's key numbers to a golden file",
        description="Write the key numbers of RUN (per algorithm and stage: selected slot and "
        "objective, every trial's state, seed and objective; the final evaluation) and a "
        "tolerance to FILE, for `uavspec verify RUN --golden FILE`.",
    )
    p.add_argument("run", help="run directory (holds results.json)")
    p.add_argument("--out", required=True, metavar="FILE", help="golden file (.yaml or .json)")
    p.add_argument(
        "--rtol", type=float, default=DEFAULT_RTOL, help=f"relative tolerance ({DEFAULT_RTOL:g})"
    )
    p.add_argument(
        "--atol", type=float, default=DEFAULT_ATOL, help=f"absolute tolerance ({DEFAULT_ATOL:g})"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from uavspec.report.golden import write_golden

    path = write_golden(Path(args.run), Path(args.out), rtol=args.rtol, atol=args.atol)
    print(f"wrote {path} (rtol {args.rtol:g}, atol {args.atol:g})")
    return 0
