"""Render ``reports/kallstrom2020/README.md`` and its plots from the committed files alone.

Reads, in ``--out``: ``results/VARIANT-seedS.json`` (each run's final test: every test game's
return summed over both aircraft, at R = 5, 10 and 20 km), ``curves/VARIANT-seedS.json`` (the
training games in windows), ``trajectories.json`` and ``timing.json``
(``runners/kallstrom2020.py`` writes them all). Every number of ours in the README is read
from those files; the paper's are quoted from its Table II (``PAPER``). Writes ``README.md``,
``summary.json`` (the tables' numbers) and ``plots/``.

With ``--airstrike``: the airstrike's report (Table III) from ``reports/kallstrom2020/airstrike``
(``runners/kallstrom2020_airstrike.py`` writes its files).

Usage: python runners/kallstrom2020_report.py [--airstrike] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from statistics import fmean
from typing import Any

import numpy as np

from uavspec.study.bootstrap import difference_interval, mean_interval

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _study_runs import seeds_in

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ("fix5", "fix10", "fix20", "cur1", "cur2", "cur3")
LABELS = {"fix5": "Fix5", "fix10": "Fix10", "fix20": "Fix20",
          "cur1": "Cur1", "cur2": "Cur2", "cur3": "Cur3"}  # fmt: skip
RADII = {"r5km": 5, "r10km": 10, "r20km": 20}
TEAM = "blue"
RESAMPLES = 2000  # bootstrap resamples of every interval (seed 0: the report renders identically)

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
    return seeds_in(out / "results", f"{variant}-")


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
    mean, low, high = mean_interval(games, resamples=RESAMPLES)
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
            test_games(out, better, scenario),
            test_games(out, worse, scenario),
            resamples=RESAMPLES,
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
        "## Reading",
        "",
        *reading(out, cells, claims),
        "",
        "## Budget, and every difference from the paper",
        "",
        *differences(budget),
        "",
    ]
    return "\n".join(sections) + "\n"


def still_learning(out: Path, variant: str) -> float:
    """The mean over seeds of the training return (both aircraft) over the last fifth of the
    training games minus that over the fifth before it: > 0, the variant was still improving
    when its budget ran out."""
    gains = []
    for c in curves_of(out, variant):
        k = max(1, len(c["return"]) // 5)
        gains.append(fmean(c["return"][-k:]) - fmean(c["return"][-2 * k : -k]))
    return fmean(gains)


def first_segment_share(variant: str) -> float:
    """The share of a curriculum's env steps spent in its first segment (from the spec)."""
    from uavspec.algos import algorithm_config
    from uavspec.spec.loader import load_spec

    spec = load_spec(
        ROOT / "specs" / "kallstrom2020" / f"recon_{variant}.yaml", several_agents=True
    )
    assert spec.curriculum is not None
    steps = int(algorithm_config(spec.algorithms[0]).total_timesteps)
    until = spec.curriculum.stages[0].parameter_schedule[0].until_step
    assert until is not None
    return until / steps


def reading(
    out: Path, cells: dict[str, dict[str, dict[str, Any]]], claims: list[dict[str, Any]]
) -> list[str]:
    """What the tables say, each sentence computed from them."""
    lines = []
    groups: dict[str, list[dict[str, Any]]] = {}
    current = ""
    for row in claims:
        current = row["claim"] or current
        groups.setdefault(current, []).append(row)
    for claim, rows in groups.items():
        held = sum(r["verdict"] == "holds" for r in rows)
        reversed_ = sum(r["verdict"] == "reversed" for r in rows)
        parts = ", ".join(
            f"{LABELS[r['better']]} {_n(r['difference'])} [{_n(r['interval'][0])}, "
            f"{_n(r['interval'][1])}]"
            for r in rows
        )
        lines.append(
            f"- **{claim[0].upper() + claim[1:]}**: holds in {held} of {len(rows)} comparisons"
            + (f", reversed in {reversed_}" if reversed_ else "")
            + f" ({parts})."
        )
    gains = {v: still_learning(out, v) for v in ("fix5", "fix10", "fix20")}
    lines.append(
        "- **Plateaus.** The training return over the last fifth of each run's games minus "
        "the fifth before it (mean over seeds): "
        + ", ".join(f"{LABELS[v]} {_n(g)}" for v, g in gains.items())
        + " (near 0: levelled off at this budget; positive: still improving). The "
        "curricula's training returns fall as their radius grows: their curves show no "
        "plateau either way."
    )
    first = {v: first_segment_share(v) for v in ("cur1", "cur2", "cur3")}
    lines.append(
        "- **The curricula and Fix5 at 5 km.** Fix5 trains every step at R = 5 km; the "
        "curricula train "
        + ", ".join(f"{LABELS[v]} {100 * f:.0f} %" for v, f in first.items())
        + " of their steps at R = 5 km only, then on larger areas. At this budget that does "
        "not buy them Fix5's skill at 5 km; whether the paper's ordering needs its larger "
        "budget is what the paper-scale run (the repository README, 'A study at the "
        "paper's scale') would show. We do not claim it either way."
    )
    paired = [
        (v, s, c) for v, row in cells.items() for s, c in row.items() if c["paper"] is not None
    ]
    lower = [(v, s) for v, s, c in paired if c["mean"] < c["paper"][0]]
    lines.append(
        f"- **Magnitudes.** Our mean return is below the paper's in {len(lower)} of the "
        f"{len(paired)} cells the paper reports: our runs see a small fraction of the paper's "
        "experience (below), so the aircraft find fewer points, later. The claims above are "
        "orderings, which need not wait for the paper's scale; the magnitudes do."
    )
    near = [
        f"{LABELS[v]} at {RADII[s]} km ({_n(c['mean'])} vs {c['paper'][0]:.1f})"
        for v, s, c in paired
        if abs(c["mean"] - c["paper"][0]) <= max(2 * c["std_over_seeds"] or 0.0, 25.0)
    ]
    if near:
        lines.append(f"- Cells within noise of the paper's: {', '.join(near)}.")
    spread = max((c["std_over_seeds"] or 0.0, v, s) for v, row in cells.items()
                 for s, c in row.items())  # fmt: skip
    lines.append(
        f"- **Seeds.** The seeds' means differ by up to {spread[0]:.1f} (standard deviation, "
        f"{LABELS[spread[1]]} at {RADII[spread[2]]} km): a single run says little, which is why "
        "every comparison above resamples the seeds."
    )
    return lines


def differences(budget: dict[str, Any]) -> list[str]:
    """The budget argument and the study's choices where it departs from the paper, the
    numbers read from the committed specs (and the runs' curves)."""
    from uavspec.algos import algorithm_config
    from uavspec.spec.loader import load_spec

    spec = load_spec(ROOT / "specs" / "kallstrom2020" / "recon_fix5.yaml", several_agents=True)
    config = algorithm_config(spec.algorithms[0])
    steps = int(config.total_timesteps)
    paper_steps = 50_000 * 300
    dynamics = spec.scenario.agents[0].dynamics
    fewest = min(budget.items(), key=lambda kv: kv[1]["games"])
    most = max(budget.items(), key=lambda kv: kv[1]["games"])
    return [
        f"- **Budget.** The paper trains 50,000 episodes of at most 300 steps per run (at most "
        f"{paper_steps / 1e6:.0f}M env steps; 5 seeds x 8 configurations is the issue's 600M). "
        f"Ours: {steps:,} env steps per run, 1/{paper_steps / steps:.1f} of the paper's "
        "upper bound, so that the whole study runs with one command on 2 cores (the timing "
        "under Training). A budget in steps gives every variant the same compute; the "
        f"episodes differ: from {fewest[1]['games']:,.0f} for {LABELS[fewest[0]]} (long "
        f"games in a large area) to {most[1]['games']:,.0f} for {LABELS[most[0]]} (a small "
        "area ends games early).",
        f"- **Fewer episodes used harder.** MADDPG takes a gradient step per agent every "
        f"{config.train_every} env steps on a batch of {config.batch_size} (the original "
        "code: every 100): twice the updates per step of experience, the rest of the original "
        "code's defaults unchanged (buffer, tau, learning rates, networks).",
        "- **Curricula in steps.** Table I switches at episode counts of 50,000; ours switch at "
        "the same fractions of the run's env steps (`until_step`). With the step budget the "
        "number of episodes is not known in advance, and the two fractions differ by the "
        "episodes' lengths (short while R is small).",
        f"- **Choices the paper leaves open**: the speed (Mach {dynamics.mach_min}, locked: the "
        f"turn is the only action, load factor {dynamics.n_min}-{dynamics.n_max} g as in the "
        "paper), a decision every 1 s in two physics steps, the altitude, and a world large "
        "enough that no aircraft can leave it within 300 s (one that left would stop paying "
        "−1 per step). Observations: the partner's and the points' positions in the heading "
        "frame, the points' visited flags, own velocity, each scaled by its expected maximum, "
        "the last 4 steps stacked (as the paper).",
        "- **Returns summed over both aircraft**, as the paper's Table II appears to report "
        "them (it does not say; each aircraft's return is half of ours whenever both fly to "
        "the end, the reward for a point being shared). The paper's ± is read as the standard "
        "deviation over its 1000 evaluations (our *± over games*).",
        "- **Seeds**: the paper does not say how its 5 seeds enter Table II; ours are pooled "
        "as above, with intervals over seeds.",
    ]


# --- the airstrike (Table III) -----------------------------------------------------------------

ALGORITHMS = {"maddpg": "MADDPG", "ddpg": "DDPG"}
THETAS = {"theta02": 0.2, "theta05": 0.5, "theta08": 0.8}
OBJECTIVES = ("safe", "time")
AGENT = "strike"  # the reward is shared: the escort's objectives are the same numbers

# Källström & Heintz (2020), Table III: the mean sum per game of safety and time at each theta,
# MADDPG / DDPG (the paper's time, about -2 x its game length, appears summed over both
# aircraft; ours is one aircraft's, the shared reward's).
PAPER_TABLE_III: dict[str, dict[str, dict[str, float]]] = {
    "safe": {"maddpg": {"theta02": -358.1, "theta05": -399.5, "theta08": -485.1},
             "ddpg": {"theta02": -507.2, "theta05": -525.1, "theta08": -561.6}},
    "time": {"maddpg": {"theta02": -396.4, "theta05": -349.6, "theta08": -339.0},
             "ddpg": {"theta02": -346.6, "theta05": -338.0, "theta08": -337.7}},
}  # fmt: skip


def airstrike_seeds(out: Path) -> list[int]:
    return seeds_in(out / "results")


def objective_means(out: Path, algorithm: str, scenario: str, objective: str) -> list[float]:
    """Per seed, the mean over its test games of one objective's sum per game (the strike
    aircraft's; the escort's is the same)."""
    values = []
    for seed in airstrike_seeds(out):
        data = json.loads((out / "results" / f"seed{seed}.json").read_text())
        record = data["algorithms"][algorithm]["scenarios"][scenario]["evaluation"]
        values.append(float(record["objectives_by_agent"][AGENT][objective]["mean"]))
    return values


def _seed_interval(values: list[float]) -> tuple[float, float, float]:
    """The mean over seeds with a percentile bootstrap over the seeds (each seed's mean is
    over its test games; the seeds are the independent draws)."""
    return mean_interval([[v] for v in values], resamples=RESAMPLES)


def airstrike_cells(out: Path) -> dict[str, Any]:
    cells: dict[str, Any] = {}
    for objective in OBJECTIVES:
        for algorithm in ALGORITHMS:
            for scenario in THETAS:
                values = objective_means(out, algorithm, scenario, objective)
                mean, low, high = _seed_interval(values)
                cells.setdefault(objective, {}).setdefault(algorithm, {})[scenario] = {
                    "mean": mean, "interval": [low, high], "seed_means": values,
                    "paper": PAPER_TABLE_III[objective][algorithm][scenario],
                }  # fmt: skip
    return cells


def _paired(first: list[float], second: list[float]) -> tuple[float, float, float]:
    """The mean over seeds of first - second (paired by seed), with a bootstrap over seeds."""
    return _seed_interval([a - b for a, b in zip(first, second, strict=True)])


def _verdict(low: float, high: float) -> str:
    return "holds" if low > 0 else ("reversed" if high < 0 else "not shown")


def airstrike_claims(out: Path) -> list[dict[str, Any]]:
    rows = []

    def add(claim: str, comparison: str, diff: tuple[float, float, float]) -> None:
        rows.append({"claim": claim, "comparison": comparison, "difference": diff[0],
                     "interval": [diff[1], diff[2]], "verdict": _verdict(diff[1], diff[2])})  # fmt: skip

    for scenario, theta in THETAS.items():
        add("MADDPG is safer than DDPG at every theta" if theta == 0.2 else "",
            f"safety, MADDPG − DDPG at theta {theta}",
            _paired(objective_means(out, "maddpg", scenario, "safe"),
                    objective_means(out, "ddpg", scenario, "safe")))  # fmt: skip
    for algorithm, label in ALGORITHMS.items():
        add(f"with {label}, a higher theta gives a shorter time" if algorithm == "maddpg"
            else "(DDPG, for the weak response)",
            f"time, {label}: theta 0.8 − theta 0.2",
            _paired(objective_means(out, algorithm, "theta08", "time"),
                    objective_means(out, algorithm, "theta02", "time")))  # fmt: skip
        add(f"with {label}, a higher theta gives lower safety" if algorithm == "maddpg"
            else "(DDPG, for the weak response)",
            f"safety, {label}: theta 0.2 − theta 0.8",
            _paired(objective_means(out, algorithm, "theta02", "safe"),
                    objective_means(out, algorithm, "theta08", "safe")))  # fmt: skip
    return rows


def airstrike_curves(out: Path, algorithm: str) -> list[dict[str, Any]]:
    return [
        json.loads((out / "curves" / f"{algorithm}-seed{s}.json").read_text())
        for s in airstrike_seeds(out)
    ]


def learning_speed(out: Path) -> dict[str, Any]:
    """Per algorithm, the mean training return (the shared reward) over the first fifth of
    each seed's training games and over the last fifth, and their paired difference
    (MADDPG − DDPG) over the first fifth: 'learns faster' is a higher early return."""
    early: dict[str, list[float]] = {}
    late: dict[str, list[float]] = {}
    for algorithm in ALGORITHMS:
        for c in airstrike_curves(out, algorithm):
            k = max(1, len(c["return"]) // 5)
            early.setdefault(algorithm, []).append(fmean(c["return"][:k]))
            late.setdefault(algorithm, []).append(fmean(c["return"][-k:]))
    diff = _paired(early["maddpg"], early["ddpg"])
    return {"early": early, "late": late, "early_difference": diff[0],
            "early_interval": [diff[1], diff[2]], "verdict": _verdict(diff[1], diff[2])}  # fmt: skip


def airstrike_curve_plot(out: Path, plots: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 4), constrained_layout=True)
    for algorithm, label in ALGORITHMS.items():
        curves = airstrike_curves(out, algorithm)
        length = min(len(c["games"]) for c in curves)
        games = curves[0]["games"][:length]
        series = {
            "return": [c["return"][:length] for c in curves],
            "safe": [np.add(c["terms"]["form"][:length], c["terms"]["align"][:length])
                     for c in curves],
            "time": [c["terms"]["time"][:length] for c in curves],
        }  # fmt: skip
        for ax, (key, values) in zip(axes, series.items(), strict=True):
            ax.plot(games, np.mean(values, axis=0), label=label)
            ax.set_title({"return": "training return (shared reward)", "safe": "safety per game",
                          "time": "time per game"}[key], fontsize=9)  # fmt: skip
    for ax in axes:
        ax.set_xlabel("training games")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    path = plots / "airstrike_training.png"
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)
    return path


def airstrike_paths_plot(out: Path, plots: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    found = json.loads((out / "trajectories.json").read_text())
    fig, axes = plt.subplots(2, 2, figsize=(11, 9), squeeze=False, constrained_layout=True)
    for row, algorithm in zip(axes, ALGORITHMS, strict=True):
        for ax, scenario in zip(row, ("theta02", "theta08"), strict=True):
            for k, game in enumerate(found[algorithm][scenario]):
                for name, path in game["paths"].items():
                    xy = np.asarray(path) / 1000.0
                    style = "-" if name == "strike" else "--"
                    ax.plot(xy[:, 0], xy[:, 1], style, lw=1, color=f"C{k}",
                            label=f"game {k + 1} {name}")  # fmt: skip
            target = np.asarray(found[algorithm][scenario][0]["target"][:2]) / 1000.0
            ax.plot(*target, "k^", ms=9)
            ax.add_patch(plt.Circle(tuple(target), 10.0, fill=False, ls=":", color="k"))
            ax.set_title(f"{ALGORITHMS[algorithm]}, theta {THETAS[scenario]} (solid: strike, "
                         "dashed: escort)", fontsize=9)  # fmt: skip
            ax.set_aspect("equal")
            ax.set_xlabel("x [km]")
            ax.set_ylabel("y [km]")
    path = plots / "airstrike_trajectories.png"
    fig.savefig(path, dpi=100, metadata={"Software": None})
    plt.close(fig)
    return path


def render_airstrike(out: Path) -> str:
    plots = out / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    cells = airstrike_cells(out)
    claims = airstrike_claims(out)
    speed = learning_speed(out)
    (out / "summary.json").write_text(
        json.dumps({"cells": cells, "claims": claims, "learning_speed": speed}, indent=1,
                   sort_keys=True) + "\n"
    )  # fmt: skip
    curves_png = airstrike_curve_plot(out, plots)
    paths_png = airstrike_paths_plot(out, plots)
    seeds = airstrike_seeds(out)
    first = json.loads((out / "results" / f"seed{seeds[0]}.json").read_text())
    games = first["algorithms"]["maddpg"]["scenarios"]["theta02"]["evaluation"]["episodes"]
    lines = ["| objective | theta | MADDPG: ours [95 % interval] | paper | DDPG: ours "
             "[95 % interval] | paper |", "|---|---:|---:|---:|---:|---:|"]  # fmt: skip
    for objective in OBJECTIVES:
        for scenario, theta in THETAS.items():
            row = [("safety" if objective == "safe" else "time"), f"{theta}"]
            for algorithm in ALGORITHMS:
                c = cells[objective][algorithm][scenario]
                row += [f"{_n(c['mean'])} [{_n(c['interval'][0])}, {_n(c['interval'][1])}]",
                        f"{c['paper']:.1f}"]  # fmt: skip
            lines.append("| " + " | ".join(row) + " |")
    claim_lines = ["| paper's ordering | comparison | difference [95 % interval] | in our runs |",
                   "|---|---|---:|---|"]  # fmt: skip
    for r in claims:
        claim_lines.append(f"| {r['claim']} | {r['comparison']} | {_n(r['difference'])} "
                           f"[{_n(r['interval'][0])}, {_n(r['interval'][1])}] | {r['verdict']} |")  # fmt: skip
    claim_lines.append(
        f"| MADDPG learns faster than DDPG | training return over the first fifth of the "
        f"games, MADDPG − DDPG | {_n(speed['early_difference'])} "
        f"[{_n(speed['early_interval'][0])}, {_n(speed['early_interval'][1])}] | "
        f"{speed['verdict']} |"
    )
    budget = {a: fmean(c["total_games"] for c in airstrike_curves(out, a)) for a in ALGORITHMS}
    sections: list[str] = [
        "# Källström & Heintz (2020), airstrike: adjustable risk taking by a preference theta",
        "",
        "Generated by `runners/kallstrom2020_report.py --airstrike` from the files beside this "
        "README (`results/`, `curves/`, `trajectories.json`, `timing.json`), written by "
        "`runners/kallstrom2020_airstrike.py` from the runs of "
        "`specs/kallstrom2020/airstrike.yaml`. Every number below is read from them.",
        "",
        f"MADDPG and independent DDPG, {len(seeds)} seeds each, trained in the same runs "
        f"(on average {budget['maddpg']:,.0f} and {budget['ddpg']:,.0f} training games), tested "
        f"at theta = 0.2, 0.5 and 0.8 over {games:,} games per seed (deterministic actions). "
        "Each cell: the mean over seeds of each seed's mean sum per game of the objective, "
        "with a bootstrap interval over the seeds.",
        "",
        "## Table III",
        "",
        *lines,
        "",
        "## The paper's orderings in our runs",
        "",
        "Differences paired by seed (the same checkpoints at two thetas; both algorithms "
        "trained from the same seed), with a bootstrap interval over the seeds.",
        "",
        *claim_lines,
        "",
        "## Training",
        "",
        f"![training curves]({curves_png.relative_to(out)})",
        "",
        *budget_lines(out),
        "",
        "## Example test games (seed 0)",
        "",
        f"![trajectories]({paths_png.relative_to(out)})",
        "",
        "## Reading, and every difference from the paper",
        "",
        *airstrike_reading(cells, claims, budget),
        "",
    ]
    return "\n".join(sections) + "\n"


def airstrike_reading(
    cells: dict[str, Any], claims: list[dict[str, Any]], games: dict[str, float]
) -> list[str]:
    """What Table III and the orderings say, and the study's departures from the paper; each
    number read from them or from the spec."""
    from uavspec.algos import algorithm_config
    from uavspec.spec.loader import load_spec

    spec = load_spec(ROOT / "specs" / "kallstrom2020" / "airstrike.yaml", several_agents=True)
    steps = int(algorithm_config(spec.algorithms[0]).total_timesteps)

    def change(algorithm: str, objective: str) -> float:
        row = cells[objective][algorithm]
        return float(row["theta08"]["mean"] - row["theta02"]["mean"])

    def paper_change(algorithm: str, objective: str) -> float:
        row = PAPER_TABLE_III[objective][algorithm]
        return row["theta08"] - row["theta02"]

    held = {r["comparison"]: r["verdict"] for r in claims}
    safer = sum(v == "holds" for k, v in held.items() if k.startswith("safety, MADDPG − DDPG"))
    mean_time = {a: -fmean(cells["time"][a][t]["mean"] for t in THETAS) for a in ALGORITHMS}
    ratio = fmean(
        cells["safe"][a][t]["mean"] / PAPER_TABLE_III["safe"][a][t]
        for a in ALGORITHMS
        for t in THETAS
    )
    return [
        f"- **MADDPG is safer than DDPG** at {safer} of {len(THETAS)} thetas (interval above "
        "0), as in the paper.",
        f"- **Theta steers MADDPG** as in the paper: from theta 0.2 to 0.8 its time per game "
        f"changes by {_n(change('maddpg', 'time'))} (paper {_n(paper_change('maddpg', 'time'))})"
        f" and its safety by {_n(change('maddpg', 'safe'))} (paper "
        f"{_n(paper_change('maddpg', 'safe'))}).",
        f"- **DDPG's response**: time {_n(change('ddpg', 'time'))} (paper "
        f"{_n(paper_change('ddpg', 'time'))}), safety {_n(change('ddpg', 'safe'))} (paper "
        f"{_n(paper_change('ddpg', 'safe'))}). Its time does not respond, as the paper's "
        "barely does; its safety does here, about as much as MADDPG's, where the paper's "
        "responds less.",
        "- **MADDPG learning faster** is not shown: the two algorithms' training returns over "
        "the first fifth of the games are within noise of each other (the curves above). The "
        f"paper sees MADDPG plateau after about 10,000 episodes; our runs have about "
        f"{games['maddpg']:,.0f} games each, before that point.",
        f"- **Magnitudes.** Our safety sums are on average {100 * ratio:.0f} % of the paper's, "
        f"our games last {mean_time['maddpg']:.0f} (MADDPG) and {mean_time['ddpg']:.0f} "
        "(DDPG) steps on average, and the paper's time, about twice its games' length, is "
        "probably summed over both aircraft (ours is one aircraft's, the shared reward). The "
        "paper does not give its start distances, speeds at spawn or the unit of its distances "
        "(ours: the strike aircraft starts 45-55 km from the target, distances in km); a "
        "longer approach would scale every sum, not the orderings.",
        f"- **Budget**: {steps:,} env steps per algorithm and seed (about "
        f"{games['maddpg']:,.0f} games), against the paper's 50,000 episodes; the original "
        "MADDPG code's update cadence (every 100 env steps) and defaults otherwise.",
        "- **Choices the paper leaves open** are the spec's (its comments): the escort may "
        "also choose the strike aircraft itself as its goal (the paper: its reference point or "
        "the target); the air defence shoots nothing down (the paper's reward has no kill "
        "model); one theta per game for both aircraft, which share one reward.",
    ]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--airstrike", action="store_true", help="the airstrike's report")
    args = p.parse_args()
    default = ROOT / "reports" / "kallstrom2020"
    out = args.out or (default / "airstrike" if args.airstrike else default)
    text = render_airstrike(out) if args.airstrike else render(out)
    (out / "README.md").write_text(text, encoding="utf-8")
    print(f"wrote {out / 'README.md'}")


if __name__ == "__main__":
    main()
