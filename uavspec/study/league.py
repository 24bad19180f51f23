"""A round robin of entrants on a two-sided game, and its record with Elo ratings.

Every ordered pair of distinct entrants ``(i, j)`` is a *pairing*: ``i`` plays the game's
first side (the team of the spec's first agent), ``j`` the second, for ``games`` games; so
each entrant plays each side against every other. Every pairing plays the same games (the
same seed: batch ``b`` of ``num_envs`` games is reset with ``seed + b``), so pairings differ
only by who plays (common random numbers). A game a side wins is a win for its entrant and a
loss for the other; a tie, or a game neither side wins, is a draw. Ratings:
:func:`uavspec.report.elo.fit_elo` over every game.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from uavspec.errors import UavspecError
from uavspec.report.elo import DisconnectedLeagueError, EloFit, Games, fit_elo
from uavspec.spec.models import Spec
from uavspec.study.entrants import Side, game_sides, side_members


@dataclass(frozen=True)
class Pairing:
    """The games of entrant ``first`` (first side) against ``second`` (second side), counted
    from ``first``'s view, and each game outcome's count."""

    first: int
    second: int
    wins: int
    draws: int
    losses: int
    outcomes: dict[str, int]


def check_entrants(spec: Spec, entrants: Sequence[str]) -> tuple[Side, Side]:
    """The game's sides, once every entrant is known to play both of them (one game built and
    every entrant resolved on each side); UavspecError naming the first bad entrant."""
    from uavspec.envs.multi_vector import GameVectorEnv

    sides = game_sides(spec)
    if len(entrants) < 2:
        raise UavspecError(f"a league needs at least 2 entrants, but got {len(entrants)}")
    repeated = sorted({e for e in entrants if entrants.count(e) > 1})
    if repeated:
        raise UavspecError(f"entrants must differ, but {', '.join(map(repr, repeated))} repeat")
    env = GameVectorEnv(spec, 1, seed=spec.seed)
    for text in entrants:
        side_members(text, sides[0], sides[1], env, spec.seed)
        side_members(text, sides[1], sides[0], env, spec.seed)
    return sides


def play_pairing(
    spec: Spec,
    sides: tuple[Side, Side],
    first: str,
    second: str,
    *,
    games: int,
    seed: int,
    num_envs: int,
    deterministic: bool = True,
) -> dict[str, Any]:
    """The :func:`~uavspec.study.game_scenarios.evaluate_games` record of ``games`` games of
    entrant ``first`` on the first side against ``second`` on the second."""
    from uavspec.study.game_scenarios import evaluate_games

    a, b = sides

    def members_of(env: Any, batch_seed: int) -> list[Any]:
        return [
            *side_members(first, a, b, env, batch_seed),
            *side_members(second, b, a, env, batch_seed),
        ]

    return evaluate_games(
        spec,
        members_of,
        episodes=games,
        seed=seed,
        num_envs=min(num_envs, games),
        primary=a.team,
        deterministic=deterministic,
    )


def play_league(
    spec: Spec,
    entrants: Sequence[str],
    *,
    games: int,
    seed: int,
    num_envs: int = 100,
    deterministic: bool = True,
    on_pairing: Callable[[Pairing], None] | None = None,
) -> list[Pairing]:
    """Every pairing of ``entrants`` (row-major: first 0 against 1, 2, ...), ``games`` games
    each; ``on_pairing`` is called with each as it ends."""
    if games < 1:
        raise UavspecError(f"games must be >= 1, but got games={games}")
    sides = check_entrants(spec, entrants)
    out = []
    for i, first in enumerate(entrants):
        for j, second in enumerate(entrants):
            if i == j:
                continue
            record = play_pairing(
                spec, sides, first, second, games=games, seed=seed, num_envs=num_envs,
                deterministic=deterministic,
            )  # fmt: skip
            wins = int(record["wins"][sides[0].team]["count"])
            losses = int(record["wins"][sides[1].team]["count"])
            pairing = Pairing(i, j, wins, games - wins - losses, losses, dict(record["outcomes"]))
            out.append(pairing)
            if on_pairing is not None:
                on_pairing(pairing)
    return out


def league_games(pairings: Sequence[Pairing], entrants: int) -> Games:
    """Every game of the pairings, for :func:`~uavspec.report.elo.fit_elo`."""
    parts = [
        Games.from_counts(p.first, p.second, p.wins, p.draws, p.losses, entrants) for p in pairings
    ]
    return Games.concat(parts)


def result_matrices(pairings: Sequence[Pairing], entrants: int) -> dict[str, np.ndarray]:
    """``wins``, ``draws``, ``losses`` (N, N): row entrant against column entrant, both sides."""
    out = {k: np.zeros((entrants, entrants), dtype=np.int64) for k in ("wins", "draws", "losses")}
    for p in pairings:
        i, j = p.first, p.second
        out["wins"][i, j] += p.wins
        out["draws"][i, j] += p.draws
        out["losses"][i, j] += p.losses
        out["wins"][j, i] += p.losses
        out["draws"][j, i] += p.draws
        out["losses"][j, i] += p.wins
    return out


def elo_record(fit: EloFit, names: Sequence[str], bootstrap_seed: int) -> dict[str, Any]:
    """A fit as JSON: its method, anchor, settings, and each entrant's rating and interval."""
    return {
        "method": "bradley_terry, draws as half wins",
        "anchor": "mean" if fit.anchor is None else names[fit.anchor],
        "base": fit.base,
        "prior_draws": fit.prior_draws,
        "level": fit.level,
        "resamples": fit.resamples,
        "undefined_resamples": fit.undefined,
        "bootstrap_seed": bootstrap_seed,
        "ratings": {n: float(r) for n, r in zip(names, fit.ratings, strict=True)},
        "intervals": {
            n: [float(lo), float(hi)] for n, (lo, hi) in zip(names, fit.intervals, strict=True)
        },
    }


def league_record(
    name: str,
    sides: Sequence[dict[str, Any]],
    entrants: Sequence[str],
    pairings: Sequence[Pairing],
    fit: EloFit | None,
    *,
    games: int,
    seed: int,
    bootstrap_seed: int,
    deterministic: bool,
) -> dict[str, Any]:
    """The league of spec ``name`` as JSON: its ``sides``, pairings, the win/draw/loss
    matrices (row vs column) and the Elo ratings with their intervals (:func:`elo_record`;
    None without a ``fit``)."""
    matrices = result_matrices(pairings, len(entrants))
    names = list(entrants)
    return {
        "spec": name,
        "sides": list(sides),
        "entrants": names,
        "games_per_pairing": games,
        "seed": seed,
        "deterministic": deterministic,
        "pairings": [
            {
                "first": names[p.first],
                "second": names[p.second],
                "wins": p.wins,
                "draws": p.draws,
                "losses": p.losses,
                "outcomes": p.outcomes,
            }
            for p in pairings
        ],
        "matrix": {k: v.tolist() for k, v in matrices.items()},
        "elo": None if fit is None else elo_record(fit, names, bootstrap_seed),
    }


def rate_league(
    name: str,
    sides: Sequence[dict[str, Any]],
    entrants: Sequence[str],
    pairings: Sequence[Pairing],
    *,
    games: int,
    seed: int,
    deterministic: bool,
    anchor: str | None = None,
    prior_draws: float = 0.0,
    resamples: int = 1000,
    level: float = 0.95,
    bootstrap_seed: int = 0,
) -> dict[str, Any]:
    """Rate played pairings: :func:`league_record`'s dict; where the league has no fit
    (:class:`~uavspec.report.elo.DisconnectedLeagueError`), ``elo`` is None and ``elo_error``
    says why (the games are kept)."""
    try:
        fit: EloFit | None = fit_elo(
            league_games(pairings, len(entrants)),
            names=list(entrants),
            anchor=None if anchor is None else list(entrants).index(anchor),
            prior_draws=prior_draws,
            resamples=resamples,
            level=level,
            seed=bootstrap_seed,
        )
        problem = None
    except DisconnectedLeagueError as error:
        fit, problem = None, str(error)
    record = league_record(
        name, sides, entrants, pairings, fit, games=games, seed=seed,
        bootstrap_seed=bootstrap_seed, deterministic=deterministic,
    )  # fmt: skip
    return record if problem is None else {**record, "elo_error": problem}


def run_league(
    spec: Spec,
    entrants: Sequence[str],
    *,
    games: int,
    seed: int,
    num_envs: int = 100,
    deterministic: bool = True,
    anchor: str | None = None,
    prior_draws: float = 0.0,
    resamples: int = 1000,
    level: float = 0.95,
    bootstrap_seed: int = 0,
    on_pairing: Callable[[Pairing], None] | None = None,
) -> dict[str, Any]:
    """Play the league and rate it (:func:`rate_league`)."""
    if anchor is not None and anchor not in entrants:
        raise UavspecError(f"anchor must be one of the entrants, but got anchor={anchor!r}")
    pairings = play_league(
        spec, entrants, games=games, seed=seed, num_envs=num_envs, deterministic=deterministic,
        on_pairing=on_pairing,
    )  # fmt: skip
    sides = [{"team": s.team, "agents": list(s.agents)} for s in game_sides(spec)]
    return rate_league(
        spec.name, sides, entrants, pairings, games=games, seed=seed,
        deterministic=deterministic, anchor=anchor, prior_draws=prior_draws,
        resamples=resamples, level=level, bootstrap_seed=bootstrap_seed,
    )  # fmt: skip


__all__ = [
    "Pairing",
    "check_entrants",
    "elo_record",
    "league_games",
    "league_record",
    "play_league",
    "play_pairing",
    "rate_league",
    "result_matrices",
    "run_league",
]
