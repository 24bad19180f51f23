"""The figure of a league (``uavspec league``): the results matrix and the Elo ratings.

Left: each row entrant's score rate against each column entrant over both sides ((wins + ½
draws) / games, colour) with its wins-draws-losses; right: the ratings with their bootstrap
intervals, best at the top. Drawn on an Agg canvas (no pyplot, no global state).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def short_labels(entrants: Sequence[str]) -> list[str]:
    """Entrants as the figure names them: a checkpoint by its file name (and ``#role``), a
    script as written; the full text where two file names would be the same."""
    short = [
        e if e.startswith("script:") else e.replace("\\", "/").rsplit("/", 1)[-1] for e in entrants
    ]
    return short if len(set(short)) == len(short) else list(entrants)


def league_figure(record: Mapping[str, Any]) -> Figure:
    """The league's figure from its record (:func:`uavspec.study.league.league_record`)."""
    entrants = list(record["entrants"])
    labels = short_labels(entrants)
    n = len(entrants)
    wins, draws, losses = (
        np.asarray(record["matrix"][k], float) for k in ("wins", "draws", "losses")
    )
    games = wins + draws + losses
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(games > 0, (wins + 0.5 * draws) / games, np.nan)
    size = max(4.0, 0.9 * n + 2.0)
    figure = Figure(figsize=(2 * size + 1.0, size))
    heat, bars = figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.2, 1.0]})
    image = heat.imshow(rate, cmap="RdYlGn", vmin=0.0, vmax=1.0)
    for i in range(n):
        for j in range(n):
            if i != j:
                text = f"{int(wins[i, j])}-{int(draws[i, j])}-{int(losses[i, j])}"
                heat.text(j, i, text, ha="center", va="center", fontsize=8)
    heat.set_xticks(range(n), labels, rotation=35, ha="right", fontsize=8)
    heat.set_yticks(range(n), labels, fontsize=8)
    k = record["games_per_pairing"]
    played = f"{k} game{'s' if k != 1 else ''}"
    heat.set_title(f"row vs column: wins-draws-losses ({played} on each side)", fontsize=9)
    figure.colorbar(image, ax=heat, fraction=0.046, pad=0.04, label="score rate of the row")
    elo = record["elo"]
    figure.suptitle(f"league on {record['spec']}", fontsize=10)
    if elo is None:
        bars.text(0.5, 0.5, "no ratings: the league is disconnected", ha="center",
                  va="center", transform=bars.transAxes, color="gray")  # fmt: skip
        bars.set_axis_off()
        figure.tight_layout()
        return figure
    ratings = np.array([elo["ratings"][e] for e in entrants])
    intervals = np.array([elo["intervals"][e] for e in entrants])
    order = np.argsort(ratings)
    y = np.arange(n)
    # a percentile interval may miss its point estimate: no negative bar
    low = np.maximum(ratings[order] - intervals[order, 0], 0.0)
    high = np.maximum(intervals[order, 1] - ratings[order], 0.0)
    bars.errorbar(ratings[order], y, xerr=[low, high], fmt="o", capsize=4, color="tab:blue")
    bars.axvline(elo["base"], color="gray", lw=0.8, ls="--")
    bars.set_yticks(y, [labels[k] for k in order], fontsize=8)
    bars.set_xlabel("Elo (Bradley-Terry)")
    anchor = "mean" if elo["anchor"] == "mean" else labels[entrants.index(elo["anchor"])]
    bars.set_title(
        f"ratings, {elo['level']:.0%} bootstrap intervals ({anchor} = {elo['base']:.0f})",
        fontsize=9,
    )
    figure.tight_layout()
    return figure


def plot_league(record: Mapping[str, Any], out: Path) -> Path:
    """Write :func:`league_figure` as a PNG file ``out``."""
    figure = league_figure(record)
    out.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(figure)
    figure.savefig(out, dpi=100, format="png")
    return out


__all__ = ["league_figure", "plot_league", "short_labels"]
