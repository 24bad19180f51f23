"""``uavspec league SPEC ENTRANT ENTRANT...``: a round robin of policies on a two-sided game.

Every entrant plays each side of the game against every other entrant, ``--games`` seeded
games per pairing (the same games for every pairing); the command prints the ratings (Elo
from a Bradley-Terry fit, draws as half wins, with percentile bootstrap intervals) and the
wins-draws-losses matrix, and writes them as JSON (``--json FILE``) or as ``league.json`` and
``league.png`` in ``--out DIR``. Entrants are written as ``uavspec evaluate --play`` sources
(see :mod:`uavspec.study.entrants`): ``script:NAME[,key=value]``, ``path`` or ``path#role``.
For a fleet self-play study (:mod:`uavspec.selfplay.league`) they are ``script:NAME`` (a
fleet script or a panel variant) or a fleet policy checkpoint.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from uavspec.commands._options import add_set_argument
from uavspec.errors import UavspecError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "league",
        help="round robin of checkpoints and scripts on a two-sided game, with Elo ratings",
        description="Play every ordered pair of ENTRANTs (each plays each side against every "
        "other) for --games seeded games, then rate them: Elo from a Bradley-Terry fit (draws "
        "count as half wins) with percentile bootstrap intervals over each pairing's games. "
        "ENTRANT: script:NAME[,key=value...] (a script's `other` defaults to the opposing "
        "side's first agent), a checkpoint path (a game checkpoint plays each side with the "
        "role trained for it) or path#role.",
    )
    p.add_argument("spec", help="spec YAML file of a game with two teams")
    p.add_argument("entrants", nargs="+", metavar="ENTRANT", help="two or more policies")
    p.add_argument("--games", type=int, default=20, help="games per pairing (default 20)")
    p.add_argument("--seed", type=int, default=None, help="env seed (default: the spec's)")
    p.add_argument("--stage", default=None, help="curriculum stage name or index")
    p.add_argument("--num-envs", type=int, default=100, help="games stepped at once (default 100)")
    p.add_argument("--stochastic", action="store_true", help="sample actions (default: mean)")
    p.add_argument(
        "--anchor",
        default=None,
        metavar="ENTRANT",
        help="the entrant rated 1500 (default: the mean rating is 1500)",
    )
    p.add_argument(
        "--prior-draws",
        type=float,
        default=0.0,
        help="virtual drawn games between every two entrants (default 0: none); > 0 "
        "regularises a league in which some group never scores against the rest",
    )
    p.add_argument("--resamples", type=int, default=1000, help="bootstrap resamples (default 1000)")
    p.add_argument("--level", type=float, default=0.95, help="interval level (default 0.95)")
    p.add_argument(
        "--bootstrap-seed", type=int, default=0, help="bootstrap generator seed (default 0)"
    )
    add_set_argument(p)
    p.add_argument("--json", default=None, metavar="FILE", help="also save the league as JSON")
    p.add_argument(
        "--out", default=None, metavar="DIR", help="write DIR/league.json and DIR/league.png"
    )
    p.set_defaults(func=run)


def print_ratings(record: dict[str, Any]) -> None:
    """The ratings, best first, with their intervals and each entrant's totals, with rich."""
    from rich.table import Table

    from uavspec._console import console

    entrants, elo, matrix = record["entrants"], record["elo"], record["matrix"]
    ranking = Table(title=f"uavspec league on {record['spec']}", show_header=True)
    for name in ("entrant", "Elo", f"{elo['level']:.0%} interval", "W-D-L", "score"):
        ranking.add_column(name, justify="left" if name == "entrant" else "right")
    for e in sorted(entrants, key=lambda e: -elo["ratings"][e]):
        i = entrants.index(e)
        w, d, l_ = (sum(matrix[k][i]) for k in ("wins", "draws", "losses"))
        low, high = elo["intervals"][e]
        score = (w + 0.5 * d) / max(w + d + l_, 1)
        ranking.add_row(
            e, f"{elo['ratings'][e]:.0f}", f"[{low:.0f}, {high:.0f}]", f"{w}-{d}-{l_}",
            f"{score:.0%}",
        )  # fmt: skip
    console().print(ranking)
    if elo["undefined_resamples"]:
        print(
            f"uavspec: warning: {elo['undefined_resamples']} of {elo['resamples']} bootstrap "
            "resamples had no fit (a group never scored) and are left out of the intervals; "
            "--prior-draws > 0 keeps every resample"
        )


def print_league(record: dict[str, Any]) -> None:
    """The ratings (:func:`print_ratings`, where the league has a fit) and the
    wins-draws-losses matrix, with rich."""
    from rich.table import Table

    from uavspec._console import console
    from uavspec.report.league_plot import short_labels

    if record["elo"] is not None:
        print_ratings(record)
    entrants, matrix = record["entrants"], record["matrix"]
    labels = dict(zip(entrants, short_labels(entrants), strict=True))
    grid = Table(title="row vs column, both sides: wins-draws-losses", show_header=True)
    grid.add_column("")
    for e in entrants:
        grid.add_column(labels[e], justify="right")
    for i, e in enumerate(entrants):
        cells = [
            "" if i == j else "-".join(str(matrix[k][i][j]) for k in ("wins", "draws", "losses"))
            for j in range(len(entrants))
        ]
        grid.add_row(labels[e], *cells)
    console().print(grid)


def _check_numbers(args: argparse.Namespace) -> None:
    for name in ("games", "num_envs", "resamples"):
        value = getattr(args, name)
        if value < 1:
            flag = "--" + name.replace("_", "-")
            raise UavspecError(f"{flag} must be >= 1, but got {flag}={value}")
    if not 0 < args.level < 1:
        raise UavspecError(f"--level must be in (0, 1), but got --level={args.level}")
    if args.prior_draws < 0:
        raise UavspecError(f"--prior-draws must be >= 0, but got --prior-draws={args.prior_draws}")


def run(args: argparse.Namespace) -> int:
    from uavspec.commands._options import parse_overrides
    from uavspec.commands._scenario import stage_spec

    _check_numbers(args)
    if args.anchor is not None and args.anchor not in args.entrants:
        raise UavspecError(
            f"--anchor must be one of the entrants, but got --anchor={args.anchor!r}"
        )
    from uavspec.commands._fleet import is_fleet_spec

    rating = {
        "anchor": args.anchor,
        "prior_draws": args.prior_draws,
        "resamples": args.resamples,
        "level": args.level,
        "bootstrap_seed": args.bootstrap_seed,
    }
    if is_fleet_spec(args.spec):
        from uavspec.selfplay.league import run_fleet_league
        from uavspec.selfplay.spec import load_fleet_study

        study = load_fleet_study(args.spec, parse_overrides(args.overrides))
        record = run_fleet_league(
            study,
            args.entrants,
            games=args.games,
            seed=study.seed if args.seed is None else args.seed,
            deterministic=not args.stochastic,
            **rating,
        )
    else:
        from uavspec.study.league import run_league

        spec = stage_spec(args.spec, args.stage, parse_overrides(args.overrides))
        record = run_league(
            spec,
            args.entrants,
            games=args.games,
            seed=spec.seed if args.seed is None else args.seed,
            num_envs=args.num_envs,
            deterministic=not args.stochastic,
            **rating,
        )
    print_league(record)
    text = json.dumps(record, indent=2) + "\n"
    if args.json:
        out = Path(args.json)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
        print(f"wrote {out}")
    if args.out:
        from uavspec.report.league_plot import plot_league

        folder = Path(args.out)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "league.json").write_text(text, encoding="utf-8")
        plot_league(record, folder / "league.png")
        print(f"wrote {folder / 'league.json'} and {folder / 'league.png'}")
    if record["elo"] is None:  # the games are written; the ratings are not defined
        raise UavspecError(record["elo_error"])
    return 0
