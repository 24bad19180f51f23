"""Elo ratings of a league: a Bradley-Terry fit with percentile bootstrap intervals (numpy).

A league is a list of games (:class:`Games`): game ``g`` puts entrant ``first[g]`` against
``second[g]`` and ``score[g]`` is the first's score, 1 (win), ½ (draw) or 0 (loss). The model
(Bradley & Terry 1952, on Elo's scale) gives entrant ``i`` the expected score
``P(i beats j) = 1 / (1 + 10^((R_j - R_i) / 400))`` against ``j``; draws count as half a win
for each side (Elo's convention: the likelihood of a draw is that of half a win and half a
loss), not as a third outcome with its own parameter (Davidson 1970). The ratings maximise the
likelihood of the scores (a damped Newton method on the natural log-strengths
``θ = R ln 10 / 400``) and are then anchored: their mean is ``base`` (1500), or one named
entrant's rating is.

The maximum-likelihood fit exists only when the league is *connected* (Ford 1957): for every
split of the entrants into two groups, each group has scored (won or drawn) against the other.
Otherwise some group is rated infinitely far from the rest: :func:`check_connected` raises a
:class:`DisconnectedLeagueError` naming that group, unless ``prior_draws > 0`` adds that many
virtual drawn games between every two entrants (a regularisation that pulls ratings towards
each other; it makes every league connected).

Intervals: a percentile bootstrap that resamples, with replacement, the games of each
*pairing* (ordered: who played which side) within that pairing, and refits; a seeded
generator, pairings drawn in the order of the entrants' names, so the output is reproducible
and does not depend on the order the entrants are listed in. A resample in which the league is
disconnected (possible with ``prior_draws = 0``) has no fit; it is left out and counted in
:attr:`EloFit.undefined`. The intervals measure the variation between the games of a pairing
(random starts, sampled actions): a pairing whose games all end alike (deterministic policies
from one fixed start) adds none, however few games it played.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from uavspec.errors import UavspecError

ELO_SCALE = 400.0 / math.log(10.0)
"""Elo points per unit of natural log-strength: ``R = ELO_SCALE * θ``."""
BASE_RATING = 1500.0


class DisconnectedLeagueError(UavspecError):
    """The league's ratings are not defined: some group never scored against the rest."""


@dataclass(frozen=True)
class Games:
    """Games of a league: ``first``, ``second`` (G,) entrant indices in [0, ``entrants``) and
    ``score`` (G,) the first's score in {0, ½, 1}."""

    first: np.ndarray
    second: np.ndarray
    score: np.ndarray
    entrants: int

    @classmethod
    def from_counts(
        cls, first: int, second: int, wins: int, draws: int, losses: int, entrants: int
    ) -> Games:
        """The ``wins + draws + losses`` games of one pairing (``first``'s wins)."""
        score = np.repeat([1.0, 0.5, 0.0], [wins, draws, losses])
        n = score.shape[0]
        return cls(np.full(n, first), np.full(n, second), score, entrants)

    @classmethod
    def concat(cls, parts: Sequence[Games]) -> Games:
        entrants = max(p.entrants for p in parts)
        return cls(
            np.concatenate([p.first for p in parts]).astype(np.int64),
            np.concatenate([p.second for p in parts]).astype(np.int64),
            np.concatenate([p.score for p in parts]).astype(np.float64),
            entrants,
        )


@dataclass(frozen=True)
class EloFit:
    """Ratings (N,) [Elo], percentile ``intervals`` (N, 2) at ``level``, from ``resamples``
    bootstrap resamples of which ``undefined`` had no fit (disconnected); ``anchor``: the
    entrant rated ``base`` (None: the mean is ``base``)."""

    ratings: np.ndarray
    intervals: np.ndarray
    level: float
    resamples: int
    undefined: int
    anchor: int | None
    base: float
    prior_draws: float


def score_matrices(games: Games) -> tuple[np.ndarray, np.ndarray]:
    """``S`` (N, N): ``S[i, j]`` i's total score against j (both sides); ``n`` (N, N) the
    games between i and j (symmetric; ``S + S.T = n``)."""
    k = games.entrants
    scores = np.zeros((k, k))
    played = np.zeros((k, k))
    np.add.at(scores, (games.first, games.second), games.score)
    np.add.at(scores, (games.second, games.first), 1.0 - games.score)
    np.add.at(played, (games.first, games.second), 1.0)
    return scores, played + played.T


def _reach(edges: np.ndarray) -> np.ndarray:
    """(..., N, N) bool: j reachable from i along ``edges`` (reflexive transitive closure)."""
    n = edges.shape[-1]
    reach = edges | np.eye(n, dtype=bool)
    for k in range(n):  # Floyd-Warshall
        reach = reach | (reach[..., :, k : k + 1] & reach[..., k : k + 1, :])
    return reach


def connected(scores: np.ndarray) -> np.ndarray:
    """(...,) bool: whether the scores (..., N, N) admit a fit: the digraph ``i -> j`` where
    i scored against j is strongly connected."""
    return _reach(scores > 0).all(axis=(-2, -1))


def check_connected(
    scores: np.ndarray, played: np.ndarray, names: Sequence[str] | None = None
) -> None:
    """Raise :class:`DisconnectedLeagueError` unless ``scores`` (N, N) admit a fit, naming an
    entrant without games, or a group that never lost a point to the others."""
    n = scores.shape[0]
    label = list(names) if names is not None else [str(i) for i in range(n)]
    idle = [label[i] for i in range(n) if played[i].sum() == 0]
    hint = "play more games, or regularise with prior_draws > 0 (league: --prior-draws)"
    if idle:
        raise DisconnectedLeagueError(f"entrants {', '.join(idle)} played no games: {hint}")
    if connected(scores):
        return
    reach = _reach(scores > 0)
    # a group nobody outside it scored against: everyone reaching into it is inside it
    for i in range(n):
        group = np.flatnonzero(reach[:, i])  # who can reach i (i's ancestors)
        if len(group) < n:
            inside = [label[j] for j in group]
            outside = [label[j] for j in range(n) if j not in set(group.tolist())]
            raise DisconnectedLeagueError(
                f"Bradley-Terry ratings are not defined: {', '.join(outside)} never scored (won "
                f"or drew) against {', '.join(inside)}, so the two groups are infinitely far "
                f"apart; {hint}"
            )


def _log_likelihood(theta: np.ndarray, scores: np.ndarray) -> np.ndarray:
    diff = theta[..., :, None] - theta[..., None, :]
    return -(scores * np.logaddexp(0.0, -diff)).sum(axis=(-2, -1))


def bradley_terry(
    scores: np.ndarray, played: np.ndarray, *, tol: float = 1e-10, max_iter: int = 200
) -> np.ndarray:
    """Maximum-likelihood log-strengths θ (..., N), mean 0, of the scores (..., N, N) against
    ``played`` (N, N) games: damped Newton steps on the concave log-likelihood (the negative
    Hessian is the Laplacian of ``n p (1 - p)``; its null space, a common shift, is removed
    by the mean-zero gauge). Every batch element must be :func:`connected`."""
    scores = np.asarray(scores, dtype=np.float64)
    n = scores.shape[-1]
    theta = np.zeros(scores.shape[:-1])
    ones = np.ones((n, n)) / n
    for _ in range(max_iter):
        diff = theta[..., :, None] - theta[..., None, :]
        p = 0.5 * (1.0 + np.tanh(0.5 * diff))  # the logistic function, without overflow
        grad = (scores - played * p).sum(axis=-1)
        w = played * p * (1.0 - p)
        fisher = np.eye(n) * w.sum(axis=-1)[..., None, :] - w + ones
        step = np.linalg.solve(fisher, grad[..., None])[..., 0]
        base = _log_likelihood(theta, scores)
        t = np.ones(theta.shape[:-1])
        for _ in range(40):  # halve until the likelihood rises (Armijo, c = 1e-4)
            trial = theta + t[..., None] * step
            gain = _log_likelihood(trial, scores) - base
            bad = gain < 1e-4 * t * (grad * step).sum(axis=-1) - 1e-12
            if not bad.any():
                break
            t = np.where(bad, t / 2, t)
        theta = theta + t[..., None] * step
        theta = theta - theta.mean(axis=-1, keepdims=True)
        if np.max(np.abs(t[..., None] * step), initial=0.0) < tol:
            break
    return theta


def _regularised(
    scores: np.ndarray, played: np.ndarray, prior_draws: float
) -> tuple[np.ndarray, np.ndarray]:
    off = 1.0 - np.eye(played.shape[-1])
    return scores + 0.5 * prior_draws * off, played + prior_draws * off


def anchored(theta: np.ndarray, anchor: int | None, base: float = BASE_RATING) -> np.ndarray:
    """Elo ratings of log-strengths θ (..., N): mean ``base``, or entrant ``anchor`` at it."""
    ref = theta.mean(axis=-1, keepdims=True) if anchor is None else theta[..., anchor : anchor + 1]
    return base + ELO_SCALE * (theta - ref)


def _resampled_scores(
    games: Games, order: Sequence[int], resamples: int, rng: np.random.Generator
) -> np.ndarray:
    """(B, N, N) score matrices of ``resamples`` bootstrap leagues: each pairing's games drawn
    with replacement from its own, pairings in the order of ``order`` (a rank per entrant)."""
    k = games.entrants
    out = np.zeros((resamples, k, k))
    pairs = sorted(
        set(zip(games.first.tolist(), games.second.tolist(), strict=True)),
        key=lambda pair: (order[pair[0]], order[pair[1]]),
    )
    for i, j in pairs:
        mine = games.score[(games.first == i) & (games.second == j)]
        drawn = mine[rng.integers(0, mine.shape[0], size=(resamples, mine.shape[0]))].sum(axis=1)
        out[:, i, j] += drawn
        out[:, j, i] += mine.shape[0] - drawn
    return out


def fit_elo(
    games: Games,
    *,
    names: Sequence[str] | None = None,
    anchor: int | None = None,
    base: float = BASE_RATING,
    prior_draws: float = 0.0,
    resamples: int = 1000,
    level: float = 0.95,
    seed: int = 0,
) -> EloFit:
    """The Elo ratings of ``games`` with bootstrap intervals (see the module docstring).
    ``names`` (N,): entrant names, for errors and the bootstrap's order (default: indices).

    Raises :class:`DisconnectedLeagueError` when the league itself has no fit."""
    if prior_draws < 0:
        raise UavspecError(f"prior_draws must be >= 0, but got prior_draws={prior_draws}")
    if not 0 < level < 1:
        raise UavspecError(f"level must be in (0, 1), but got level={level}")
    scores, played = _regularised(*score_matrices(games), prior_draws)
    check_connected(scores, played, names)
    ratings = anchored(bradley_terry(scores, played), anchor, base)
    labels = list(names) if names is not None else [f"{i:09d}" for i in range(games.entrants)]
    order = np.argsort(np.argsort(labels, kind="stable"), kind="stable").tolist()
    boot = _resampled_scores(games, order, resamples, np.random.default_rng(seed))
    boot, _ = _regularised(boot, played, prior_draws)
    ok = connected(boot)
    draws = np.full((resamples, games.entrants), np.nan)
    if ok.any():
        draws[ok] = anchored(bradley_terry(boot[ok], played), anchor, base)
    tail = 50.0 * (1.0 - level)
    if ok.any():
        intervals = np.nanpercentile(draws, [tail, 100.0 - tail], axis=0).T
    else:
        intervals = np.full((games.entrants, 2), np.nan)
    return EloFit(
        ratings=ratings,
        intervals=intervals,
        level=level,
        resamples=resamples,
        undefined=int((~ok).sum()),
        anchor=anchor,
        base=base,
        prior_draws=prior_draws,
    )


__all__ = [
    "BASE_RATING",
    "ELO_SCALE",
    "DisconnectedLeagueError",
    "EloFit",
    "Games",
    "anchored",
    "bradley_terry",
    "check_connected",
    "connected",
    "fit_elo",
    "score_matrices",
]
