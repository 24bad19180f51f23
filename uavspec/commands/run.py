"""``uavspec run SPEC``: the whole study — every stage's trials (Optuna), carry-over of the best
policy, the final evaluation, results.json, manifest.json and the report.

Run again on the same ``--out`` to resume: finished trials are kept, interrupted ones rerun.
Exit codes: 0 done, 1 a stage had no usable trial, 2 bad input, 130 interrupted.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from types import FrameType

from uavspec.commands._options import add_set_argument

# numpy must stay single-threaded (determinism, and the envs are batched already)
for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

_EPILOG = """\
Output: progress bars and the summary tables on a terminal; redirected, the summary tables are
plain text at their full width. --no-progress keeps the summary, --quiet prints nothing on
success (warnings and errors go to stderr).

--quick: budgets (timesteps, episodes), eval_every and schedule switch points / 10, at most
2 trials per stage, at most 10 episodes per training evaluation, 20 final evaluation
episodes, 2 repeat seeds;
default --out runs/NAME-quick. A fleet self-play study (a spec with `game` and `self_play`):
--quick divides its rounds and the cloning stage by 10 and its games per round by 4.

Outputs in RUN: manifest.json, optuna.db (default storage), tb/STAGE/ALGO/slot-K/ (TensorBoard
events, metrics.jsonl, perf.jsonl, checkpoint.pt), results.json, report/.
--storage postgresql://user:password@host/db: this process is one more worker (see
`uavspec worker`); all processes must share the same --out folder."""


def add_study_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", help="spec YAML file")
    p.add_argument("--out", default=None, metavar="DIR", help="run folder (default runs/NAME)")
    p.add_argument("--quick", action="store_true", help="reduced smoke-run budget (see below)")
    p.add_argument("--device", default="cpu", help="torch device: cpu, cuda or auto")
    add_set_argument(p)
    p.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bars (the final summary and the run folder are still printed)",
    )
    p.add_argument(
        "-q", "--quiet", action="store_true", help="print nothing but warnings and errors"
    )
    p.add_argument("--poll", type=float, default=2.0, metavar="S", help="wait between polls")
    p.add_argument(
        "--max-idle",
        type=float,
        default=6 * 3600,
        metavar="S",
        help="give up after S seconds of waiting with no trial finishing anywhere",
    )


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "run",
        help="run (or resume) a spec's whole study",
        description="Run every curriculum stage's trials for every algorithm (Optuna: search, "
        "pruning, selection), carry the selected policy into the next stage, evaluate the last "
        "stage's selection on the evaluation scenario and write results.json and the report.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_study_arguments(p)
    p.add_argument(
        "--storage",
        default=None,
        metavar="URL",
        help="Optuna RDB URL shared with workers (default sqlite:///RUN/optuna.db, one process)",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=1,
        metavar="J",
        help="local processes working on the study (one CPU core each; the numbers are "
        "the same for any J)",
    )
    p.add_argument("--no-report", action="store_true", help="do not render RUN/report/")
    p.set_defaults(func=run)


def sigterm_as_interrupt() -> None:
    """Stop cleanly on SIGTERM too (trial failed as interrupted, exit 130)."""

    def handler(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, handler)


def run(args: argparse.Namespace) -> int:
    from uavspec.commands._options import parse_overrides
    from uavspec.study.runner import run_study
    from uavspec.study.trial import StudyFailed

    sigterm_as_interrupt()
    from uavspec.commands._fleet import is_fleet_spec, run_fleet

    if is_fleet_spec(args.spec):
        return run_fleet(args, parse_overrides(args.overrides))
    try:
        run_study(
            args.spec,
            out=args.out,
            storage=args.storage,
            quick=args.quick,
            overrides=parse_overrides(args.overrides),
            device=args.device,
            progress=not (args.no_progress or args.quiet),
            summary=not args.quiet,
            render=not args.no_report,
            argv=["uavspec", *sys.argv[1:]],
            poll_s=args.poll,
            max_idle_s=args.max_idle,
            jobs=args.jobs,
        )
    except StudyFailed as error:
        print(f"uavspec: study failed: {error}", file=sys.stderr)
        return 1
    return 0
