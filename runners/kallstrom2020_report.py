"""Render ``reports/kallstrom2020/README.md`` and its plots from the committed files alone.

Reads, in ``--out``: ``results/VARIANT-seedS.json`` (each run's final test: every test game's
return summed over both aircraft, at R = 5, 10 and 20 km), ``curves/VARIANT-seedS.json`` (the
training games in windows), ``trajectories.json`` and ``timing.json``
(``runners/kallstrom2020.py`` writes them all). Every number of ours in the README is read
from those files; the paper's are quoted from its Table II (``PAPER``). Writes ``README.md``,
``summary.json`` (the tables' numbers) and ``plots/``.

Usage: python runners/kallstrom2020_report.py [--out reports/kallstrom2020]
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from statistics import fmean
from typing import Any

import numpy as np

from uavspec.report.bootstrap import difference_interval, mean_interval

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ("fix5", "fix10", "fix20", "cur1", "cur2", "cur3")
LABELS = {"fix5": "Fix5", "fix10": "Fix10", "fix20": "Fix20",
          "cur1": "Cur1", "cur2": "Cur2", "cur3": "Cur3"}  # fmt: skip
RADII = {"r5km": 5, "r10km": 10, "r20km": 20}
TEAM = "blue"

# Källström & Heintz (2020), Table II: mean ± std of the return (apparently summed over both
# aircraft) over 1000 evaluations, per training variant and test radius; blank: not reported.
PAPER: dict[str, dict[str, tuple[float, float]]] = {
    "fix5": {"r5km": (58.3, 15.7), "r20km": (-454.1, 165.4)},
    "fix10": {"r10km": (-252.1, 141.2), "r20km": (-403.7, 167.6)},
    "fix20": {"r20km": (-587.0, 26.4)},
    "cur1": {"r5km": (80.8, 56.7), "r20km": (-146.1, 136.1)},
    "cur2": {"r5km": (60.8, 105.0), "r20km": (-184.5, 156.1)},
    "cur3": {"r5km": (81.4, 51.0), "r20km": (-177.0, 156.2)},
}

# The paper's orderings (the targets), each (better, worse, radius).
CLAIMS: list[tuple[str, str, str, str]] = [
    ("a curriculum beats Fix20 at 20 km", "cur1", "fix20", "r20km"),
    ("", "cur2", "fix20", "r20km"),
    ("", "cur3", "fix20", "r20km"),
    ("Fix10 beats Fix5 at 20 km", "fix10", "fix5", "r20km"),
    ("the curricula beat Fix5 at 5 km", "cur1", "fix5", "r5km"),
    ("", "cur2", "fix5", "r5km"),
    ("", "cur3", "fix5", "r5km"),
]


# --- reading ---------------------------------------------------------------------------------


def seeds_of(out: Path, variant: str) -> list[int]:
    found = []
    for path in (out / "results").glob(f"{variant}-seed*.json"):
        match = re.fullmatch(rf"{variant}-seed(\d+)\.json", path.name)
        if match:
            found.append(int(match.group(1)))
    return sorted(found)


def tests_of(out: Path, variant: str, seed: int) -> dict[str, dict[str, Any]]:
    """Scenario -> the final test's record of one run."""
    data = json.loads((out / "results" / f"{variant}-seed{seed}.json").read_text())
    algorithm = data["algorithms"]["maddpg"]
    return {name: cell["evaluation"] for name, cell in algorithm["scenarios"].items()}


def test_games(out: Path, variant: str, scenario: str) -> list[list[float]]:
    """Per seed, every test game's return summed over both aircraft."""
    return [
        tests_of(out, variant, s)[scenario]["returns_by_team"][TEAM]["games"]
        for s in seeds_of(out, variant)
    ]


def searched_rates(out: Path, variant: str, scenario: str) -> list[float]:
    """Per seed, the share [%] of test games where every point was visited."""
    return [
        100.0 * tests_of(out, variant, s)[scenario]["wins"][TEAM]["rate"]
        for s in seeds_of(out, variant)
    ]


def curves_of(out: Path, variant: str) -> list[dict[str, Any]]:
    return [
        json.loads((out / "curves" / f"{variant}-seed{s}.json").read_text())
        for s in seeds_of(out, variant)
    ]


# --- numbers ---------------------------------------------------------------------------------


def cell_numbers(out: Path, variant: str, scenario: str) -> dict[str, Any]:
    """One (variant, radius) cell: the mean over seeds of each seed's mean summed return with
    its two-level 95 % interval, the standard deviation over every test game (the paper's ±)
    and between the seeds' means, and the share searched."""
    games = test_games(out, variant, scenario)
    mean, low, high = mean_interval(games)
    seed_means = [fmean(g) for g in games]
    return {
        "seeds": len(games),
        "games_per_seed": len(games[0]),
        "mean": mean,
        "interval": [low, high],
        "std_over_games": float(np.std(np.concatenate(games))),
        "std_over_seeds": float(np.std(seed_means, ddof=1)) if len(games) > 1 else None,
        "seed_means": seed_means,
        "searched_pct": fmean(searched_rates(out, variant, scenario)),
        "paper": PAPER.get(variant, {}).get(scenario),
    }


def claim_rows(out: Path) -> list[dict[str, Any]]:
    rows = []
    for text, better, worse, scenario in CLAIMS:
        diff, low, high = difference_interval(
            test_games(out, better, scenario), test_games(out, worse, scenario)
        )
        verdict = "holds" if low > 0 else ("reversed" if high < 0 else "not shown")
        rows.append({"claim": text, "better": better, "worse": worse, "scenario": scenario,
                     "difference": diff, "interval": [low, high], "verdict": verdict})  # fmt: skip
    return rows


# --- tables ----------------------------------------------------------------------------------


def _n(x: float) -> str:
    return f"{x:+.1f}".replace("+-", "-") if x < 0 else f"{x:.1f}"


def main_table(cells: dict[str, dict[str, dict[str, Any]]]) -> str:
    lines = ["| trained with | test R | ours: mean [95 % interval] | ± over games | ± over seeds "
             "| all points found | paper (Table II) |",
             "|---|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for variant in VARIANTS:
        for scenario, km in RADII.items():
            c = cells[variant][scenario]
            paper = f"{c['paper'][0]:.1f} ± {c['paper'][1]:.1f}" if c["paper"] else "–"
            over_seeds = "–" if c["std_over_seeds"] is None else f"{c['std_over_seeds']:.1f}"
            lines.append(
                f"| {LABELS[variant]} | {km} km | {_n(c['mean'])} [{_n(c['interval'][0])}, "
                f"{_n(c['interval'][1])}] | {c['std_over_games']:.1f} | {over_seeds} | "
                f"{c['searched_pct']:.1f} % | {paper} |"
            )
    return "\n".join(lines)


def claim_table(rows: list[dict[str, Any]]) -> str:
    lines = ["| paper's ordering | comparison | difference [95 % interval] | in our runs |",
             "|---|---|---:|---|"]  # fmt: skip
    for r in rows:
        lines.append(
            f"| {r['claim']} | {LABELS[r['better']]} − {LABELS[r['worse']]} at "
            f"{RADII[r['scenario']]} km | {_n(r['difference'])} [{_n(r['interval'][0])}, "
            f"{_n(r['interval'][1])}] | {r['verdict']} |"
        )
    return "\n".join(lines)


# --- plots -----------------------------------------------------------------------------------


def learning_curves(out: Path, plots: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for variant in VARIANTS:
        curves = curves_of(out, variant)
        length = min(len(c["games"]) for c in curves)
        games = curves[0]["games"][:length]
        for ax, key in zip(axes, ("return", "searched"), strict=True):
            values = np.mean([c[key][:length] for c in curves], axis=0)
            ax.plot(games, values * (100.0 if key == "searched" else 1.0), label=LABELS[variant])
    axes[0].set_ylabel("training return, both aircraft (mean over seeds)")
    axes[1].set_ylabel("training games with every point found [%]")
    for ax in axes:
        ax.set_xlabel("training games")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Training (windows of {curves_of(out, VARIANTS[0])[0]['window']} games; the "
                 "curricula's radius grows, so their curves are not comparable across time)",
                 fontsize=9)  # fmt: skip
    path = plots / "training.png"
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)
    return path


def trajectory_plot(out: Path, plots: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    found = json.loads((out / "trajectories.json").read_text())
    shown = [v for v in ("fix5", "fix20", "cur1") if v in found]
    fig, axes = plt.subplots(len(shown), 3, figsize=(12, 4 * len(shown)), squeeze=False,
                             constrained_layout=True)  # fmt: skip
    for row, variant in zip(axes, shown, strict=True):
        for ax, (scenario, km) in zip(row, RADII.items(), strict=True):
            game = found[variant][scenario][0]
            ax.add_patch(plt.Circle((0, 0), km, fill=False, ls="--", color="grey"))
            for name, path in game["paths"].items():
                xy = np.asarray(path) / 1000.0
                ax.plot(xy[:, 0], xy[:, 1], lw=1, label=name)
                ax.plot(*xy[0], "o", ms=4, color=ax.lines[-1].get_color())
            pts = np.asarray(game["points"]) / 1000.0
            ax.scatter(pts[:, 0], pts[:, 1], marker="*", s=90, color="k", label="points")
            ax.set_title(f"{LABELS[variant]} at {km} km: {game['outcome']}, "
                         f"{game['length']} s", fontsize=9)  # fmt: skip
            ax.set_aspect("equal")
            ax.set_xlabel("x [km]")
            ax.set_ylabel("y [km]")
    axes[0][0].legend(fontsize=7)
    path = plots / "trajectories.png"
    fig.savefig(path, dpi=100, metadata={"Software": None})
    plt.close(fig)
    return path


# --- the report ------------------------------------------------------------------------------


def budget_lines(out: Path) -> list[str]:
    timing_file = out / "timing.json"
    if not timing_file.exists():
        return ["(no timing.json: the runs' wall times were not recorded)"]
    timing = json.loads(timing_file.read_text())
    walls = timing["runs"]
    lines = [f"- {len(walls)} runs, {fmean(walls.values()) / 60:.1f} min each on average "
             f"(longest {max(walls.values()) / 60:.1f} min)."]  # fmt: skip
    if "study_wall_s" in timing:
        lines.append(f"- The whole study: {timing['study_wall_s'] / 60:.1f} min with "
                     f"{timing['jobs']} jobs.")  # fmt: skip
    return lines


def training_budget(out: Path) -> dict[str, Any]:
    curves = {v: curves_of(out, v) for v in VARIANTS}
    return {
        v: {
            "games": fmean(c["total_games"] for c in cs),
            "steps": fmean(c["steps"][-1] for c in cs),
        }
        for v, cs in curves.items()
    }


def render(out: Path) -> str:
    plots = out / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    cells = {v: {s: cell_numbers(out, v, s) for s in RADII} for v in VARIANTS}
    claims = claim_rows(out)
    budget = training_budget(out)
    summary = {"cells": cells, "claims": claims, "budget": budget}
    (out / "summary.json").write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    curves_png = learning_curves(out, plots)
    paths_png = trajectory_plot(out, plots)
    seeds = cells["fix5"]["r5km"]["seeds"]
    per_seed = cells["fix5"]["r5km"]["games_per_seed"]
    budget_rows = "\n".join(
        f"| {LABELS[v]} | {b['games']:,.0f} | {b['steps']:,.0f} |" for v, b in budget.items()
    )
    sections = [
        "# Källström & Heintz (2020), reconnaissance: curricula over the area's radius",
        "",
        "Generated by `runners/kallstrom2020_report.py` from the files beside this README "
        "(`results/`, `curves/`, `trajectories.json`, `timing.json`), which "
        "`runners/kallstrom2020.py` (`make kallstrom2020`) wrote from the runs of "
        "`specs/kallstrom2020/recon_*.yaml`. Every number below is read from them.",
        "",
        "Two aircraft (MADDPG: one shared actor, a centralised critic each) search for 3 points "
        "of interest inside a circle of radius R; 50 per point found, −1 per step, per "
        "aircraft; at most 300 steps of 1 s. Six training variants: a fixed R of 5, 10 or 20 km "
        "(Fix5, Fix10, Fix20) and the three curricula of Table I, which draw R per episode "
        "from intervals that switch at episode counts (Cur1-3). Each variant is trained with "
        f"{seeds} seeds and tested at R = 5, 10 and 20 km over {per_seed:,} games per seed "
        "(deterministic actions, the same test games for every variant).",
        "",
        "## Table II",
        "",
        "The return of a test game summed over both aircraft (as the paper's numbers appear to "
        "be). *Mean*: the mean over seeds of each seed's mean, with a two-level bootstrap "
        "interval (the seeds resampled, then each seed's games); *± over games*: the standard "
        "deviation over every test game of every seed (what the paper's ± over 1000 "
        "evaluations measures); *± over seeds*: the standard deviation of the seeds' means.",
        "",
        main_table(cells),
        "",
        "## The paper's orderings in our runs",
        "",
        "A difference of means over seeds, with a two-level bootstrap interval of each side; "
        "*holds*: the interval lies above 0; *not shown*: it includes 0; *reversed*: below 0.",
        "",
        claim_table(claims),
        "",
        "## Training",
        "",
        f"![training curves]({curves_png.relative_to(out)})",
        "",
        "| variant | training games (mean over seeds) | env steps (games x their lengths) |",
        "|---|---:|---:|",
        budget_rows,
        "",
        *budget_lines(out),
        "",
        "## Example test games (seed 0)",
        "",
        f"![trajectories]({paths_png.relative_to(out)})",
        "",
    ]
    return "\n".join(sections) + "\n"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "kallstrom2020")
    args = p.parse_args()
    notes = args.out / "NOTES.md"
    text = render(args.out)
    if notes.exists():  # the hand-written reading of the results and the budget argument
        text += "\n" + notes.read_text()
    (args.out / "README.md").write_text(text, encoding="utf-8")
    print(f"wrote {args.out / 'README.md'}")


if __name__ == "__main__":
    main()
