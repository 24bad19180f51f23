"""``uavspec worker SPEC --storage URL``: run trials of a shared study until none is left.

Start any number of workers (on one machine or many) on the same spec, storage and ``--out``
folder; each takes the next free trial slot whose previous stage is finished. Then
``uavspec run SPEC --storage URL --out DIR`` finishes: it waits for the last trials,
evaluates and writes results.json and the report.
"""

from __future__ import annotations

import argparse
import sys

from uavspec.commands.run import add_study_arguments, sigterm_as_interrupt


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "worker",
        help="run trials of a study shared through an Optuna RDB storage",
        description="Loop: take the first (algorithm, stage) with a free trial slot whose "
        "previous stage is finished, run one trial, repeat; wait while the only work left runs "
        "elsewhere; then retrain the selected chains with the evaluation's repeat_seeds that "
        "no other process has claimed (claims live in the shared --out folder); exit when "
        "every planned trial and chain is finished.",
    )
    add_study_arguments(p)
    p.add_argument(
        "--storage",
        required=True,
        metavar="URL",
        help="Optuna RDB URL, e.g. postgresql://user:password@host:5432/db",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from uavspec.commands._options import parse_overrides
    from uavspec.study.runner import run_worker

    sigterm_as_interrupt()
    from uavspec.commands._fleet import is_fleet_spec, work_fleet

    if is_fleet_spec(args.spec):
        return work_fleet(args, parse_overrides(args.overrides))
    failed = run_worker(
        args.spec,
        storage=args.storage,
        out=args.out,
        quick=args.quick,
        overrides=parse_overrides(args.overrides),
        device=args.device,
        progress=not (args.no_progress or args.quiet),
        poll_s=args.poll,
        max_idle_s=args.max_idle,
    )
    for message in failed.values():
        print(f"uavspec: {message}", file=sys.stderr)
    return 1 if failed else 0
