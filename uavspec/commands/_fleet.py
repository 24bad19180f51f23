"""``uavspec run`` of a fleet self-play study (a spec with ``game`` and ``self_play``)."""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from uavspec._console import console
from uavspec.errors import UavspecError


def is_fleet_spec(path: str) -> bool:
    """Whether ``path`` holds a fleet study (read errors are left to the loader)."""
    from uavspec.selfplay.spec import is_fleet_study
    from uavspec.spec.loader import load_spec_data

    data, _ = load_spec_data(path)
    return is_fleet_study(data)


def is_fleet_game(path: str) -> bool:
    """Whether ``path`` holds a bare fleet game (only :class:`FleetGame` keys, no ``name``)."""
    from uavspec.fleet.config import FleetGame
    from uavspec.spec.loader import load_spec_data

    data, _ = load_spec_data(path)
    return bool(data) and "name" not in data and set(data) <= set(FleetGame.model_fields)


@contextlib.contextmanager
def _bars(enabled: bool) -> Iterator[Callable[[str, int, int], None] | None]:
    out = console()
    if not enabled or not out.is_terminal:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn("{task.description:<20}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=out,
    ) as bar:
        tasks: dict[str, Any] = {}

        def progress(what: str, done: int, total: int) -> None:
            if what not in tasks:
                tasks[what] = bar.add_task(what, total=total)
            bar.update(tasks[what], completed=done, total=total)

        yield progress


def _folder(args: argparse.Namespace, name: str) -> Path:
    return Path(args.out) if args.out else Path("runs") / (name + ("-quick" if args.quick else ""))


def work_fleet(args: argparse.Namespace, overrides: dict[str, Any]) -> int:
    """``uavspec worker`` of a fleet study: run its free seeds until all are finished."""
    from uavspec.selfplay.spec import load_fleet_study
    from uavspec.selfplay.study import quick
    from uavspec.selfplay.work import work

    study = load_fleet_study(args.spec, overrides)
    if args.quick:
        study = quick(study)
    if not study.seeds:
        raise UavspecError(
            "uavspec worker needs a fleet study with `seeds: [...]` (its work units)"
        )
    folder = _folder(args, study.name)
    work(study, folder, args.storage, poll_s=args.poll, max_idle_s=args.max_idle)
    return 0


def run_fleet(args: argparse.Namespace, overrides: dict[str, Any]) -> int:
    from uavspec.selfplay.spec import load_fleet_study
    from uavspec.selfplay.study import quick, run_fleet_study

    study = load_fleet_study(args.spec, overrides)
    if args.quick:
        study = quick(study)
    folder = _folder(args, study.name)
    if study.seeds:
        from uavspec.selfplay.work import run_fleet_seeds

        summary = run_fleet_seeds(
            study, folder, storage=args.storage, jobs=args.jobs, poll_s=args.poll
        )
        if not args.quiet:
            low, high = summary["win_interval"]
            console().print(
                f"{study.name}: seeds {summary['seeds']}; against the panel: win "
                f"{summary['test']['win']:.3f} [{low:.3f}, {high:.3f}] (seeds, then games)\n"
                f"run folder: {folder}"
            )
        return 0
    if args.storage is not None or args.jobs != 1:
        raise UavspecError(
            "a fleet study of one seed is one sequence of rounds: --storage and --jobs need "
            "`seeds: [...]` in the spec (each seed is a work unit)"
        )
    with _bars(not (args.no_progress or args.quiet)) as progress:
        summary = run_fleet_study(study, folder, progress=progress)
    if not args.quiet:
        test = summary["test"]
        console().print(
            f"{study.name}: {summary['rounds']} rounds, {summary['samples']} decision steps; "
            f"against the panel ({summary['test_games']} games): win {test['win']:.3f}, "
            f"score {test['score']:.1f}, fighters lost {test['fighters_lost']:.2f}, "
            f"units destroyed {test['units_destroyed']:.2f}\nrun folder: {folder}"
        )
    return 0
