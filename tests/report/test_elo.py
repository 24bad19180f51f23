"""Bradley-Terry Elo ratings with bootstrap intervals: known answers, a synthetic league with
known strengths, entrant order, disconnected leagues."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uavspec.report.elo import (
    ELO_SCALE,
    DisconnectedLeagueError,
    Games,
    fit_elo,
    score_matrices,
)


def synthetic_league(ratings: np.ndarray, games: int, rng: np.random.Generator) -> Games:
    """``games`` games per ordered pairing, won with the Bradley-Terry probability."""
    parts = []
    n = len(ratings)
    for i in range(n):
        for j in range(n):
            if i != j:
                p = 1.0 / (1.0 + 10.0 ** ((ratings[j] - ratings[i]) / 400.0))
                wins = int(rng.binomial(games, p))
                parts.append(Games.from_counts(i, j, wins, 0, games - wins, n))
    return Games.concat(parts)


def test_score_matrices_count_both_sides_and_draws_as_halves() -> None:
    games = Games.concat([Games.from_counts(0, 1, 2, 1, 0, 3), Games.from_counts(1, 0, 1, 0, 1, 3)])
    scores, played = score_matrices(games)
    # 0 vs 1: 2 wins, 1 draw (0: 2.5, 1: 0.5); 1 vs 0: 1 win, 1 loss (1 each)
    np.testing.assert_array_equal(scores, [[0, 3.5, 0], [1.5, 0, 0], [0, 0, 0]])
    np.testing.assert_array_equal(played, [[0, 5, 0], [5, 0, 0], [0, 0, 0]])


def test_two_entrants_rating_gap_is_the_log_odds_of_the_score() -> None:
    """A scores 3 wins + 2 draws = 4 of 6 against B: R_A - R_B = 400 log10(4 / 2)."""
    games = Games.from_counts(0, 1, 3, 2, 1, 2)
    fit = fit_elo(games, resamples=10)
    assert fit.ratings[0] - fit.ratings[1] == pytest.approx(400 * math.log10(2), abs=1e-9)
    assert fit.ratings.mean() == pytest.approx(1500.0, abs=1e-9)
    anchored = fit_elo(games, anchor=1, base=1000.0, resamples=10)
    assert anchored.ratings[1] == 1000.0
    np.testing.assert_array_equal(anchored.intervals[1], [1000.0, 1000.0])


def test_elo_recovers_known_strengths_on_a_synthetic_league() -> None:
    true = np.array([1200.0, 1350.0, 1500.0, 1550.0, 1700.0, 1900.0])
    games = synthetic_league(true, 100, np.random.default_rng(7))  # 1,000 games per entrant
    fit = fit_elo(games, resamples=1000, seed=1)
    centred = true - true.mean() + 1500.0
    error = np.abs(fit.ratings - centred)
    assert error.max() < 40.0  # about 3 standard errors (about 12 Elo each)
    assert fit.undefined == 0
    low, high = fit.intervals.T
    assert np.all(high - low < 100.0)
    covered = (low <= centred) & (centred <= high)
    assert covered.sum() >= 5  # 95 % intervals: all six cover with probability ~0.75-0.8


def test_bootstrap_intervals_have_about_their_nominal_coverage() -> None:
    """Over 40 small leagues (4 entrants, 30 games per ordered pairing), 90 % intervals
    cover the true (mean-centred) ratings about 90 % of the time."""
    rng = np.random.default_rng(3)
    hits = []
    for league in range(40):
        true = rng.normal(1500.0, 150.0, size=4)
        fit = fit_elo(synthetic_league(true, 30, rng), resamples=300, level=0.9, seed=league)
        centred = true - true.mean() + 1500.0
        hits += ((fit.intervals[:, 0] <= centred) & (centred <= fit.intervals[:, 1])).tolist()
    assert 0.8 <= np.mean(hits) <= 0.97


def test_ratings_and_intervals_do_not_depend_on_the_entrants_order() -> None:
    true = np.array([1400.0, 1500.0, 1650.0, 1450.0])
    games = synthetic_league(true, 20, np.random.default_rng(0))
    names = ["alpha", "bravo", "charlie", "delta"]
    fit = fit_elo(games, names=names, resamples=200, seed=5)
    perm = np.array([2, 0, 3, 1])  # new index k holds old entrant perm[k]
    new_of_old = np.argsort(perm)
    shuffled = Games(new_of_old[games.first], new_of_old[games.second], games.score, 4)
    refit = fit_elo(shuffled, names=[names[k] for k in perm], resamples=200, seed=5)
    np.testing.assert_allclose(refit.ratings, fit.ratings[perm], rtol=0, atol=1e-8)
    np.testing.assert_allclose(refit.intervals, fit.intervals[perm], rtol=0, atol=1e-8)


def test_a_league_in_which_a_group_never_scores_has_a_clear_error() -> None:
    # a beats b and c always, b beats c always: nobody ever took a point off a
    parts = [Games.from_counts(0, 1, 5, 0, 0, 3), Games.from_counts(1, 2, 5, 0, 0, 3)]
    parts += [Games.from_counts(2, 0, 0, 0, 5, 3)]
    games = Games.concat(parts)
    with pytest.raises(DisconnectedLeagueError, match=r"b, c never scored .* against a\b"):
        fit_elo(games, names=["a", "b", "c"])
    regularised = fit_elo(games, names=["a", "b", "c"], prior_draws=1.0, resamples=50)
    assert regularised.ratings[0] > regularised.ratings[1] > regularised.ratings[2]
    assert np.all(np.isfinite(regularised.intervals))


def test_an_entrant_without_games_is_named() -> None:
    games = Games.from_counts(0, 1, 2, 1, 2, 3)
    with pytest.raises(DisconnectedLeagueError, match="entrants c played no games"):
        fit_elo(games, names=["a", "b", "c"])


def test_resamples_without_a_fit_are_counted_not_rated() -> None:
    """One win in 20 games: some resamples draw none of it and have no fit."""
    games = Games.from_counts(0, 1, 1, 0, 19, 2)
    fit = fit_elo(games, resamples=400, seed=0)
    # P(a resample holds no win) = (19/20)^20 ~ 0.36
    assert 0.25 < fit.undefined / 400 < 0.47
    assert np.all(np.isfinite(fit.intervals))
    assert math.isclose(ELO_SCALE, 400 / math.log(10))
