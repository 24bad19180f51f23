"""Render ``reports/chen2024/README.md`` and its plots from the committed files alone.

Reads, in ``--out``: ``results/VARIANT-seedS.json`` (each run's final test), ``games/
VARIANT-seedS.jsonl`` (each run's training games), ``trajectories.json`` and ``timing.json``
(``runners/chen2024.py`` writes them all). Every number of ours in the README is read from
those files; the paper's numbers are quoted from its text (``PAPER``). Writes ``README.md``,
``summary.json`` (the tables' numbers) and ``plots/``.

Usage: python runners/chen2024_report.py [--out reports/chen2024]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from statistics import fmean
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _study_runs import seeds_in

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ("original", "redesigned")
ABLATIONS = ("ablation_elapsed_time",)  # one seed: Eq. 33 read as minus the elapsed time
ALL = VARIANTS + ABLATIONS
TEAMS = {"attacker": "attackers", "defender": "defenders"}
WINDOW = 10  # games per point of the learning curves (the paper's Figures 7 and 14)

# The paper's results (Chen et al. 2024, Section 6 and the abstract), as printed: rates [%].
# Original: "the success rate of the attacker is only half of that of the defender", 3.2 % ties
# (Fig. 13): 1:2 of the 96.8 % not tied. Redesign (Fig. 15): 45.3 / 31.5 / 23.2. Changed start
# (Fig. 16): "the winning rate of the defender increases from 31.5% to 45.3%, and the attacker's
# winning rate increases from 45.3 to 53.3%" (together 98.6 %: ties 1.4 % if both hold).
PAPER: dict[str, dict[str, float | None]] = {
    "original/paper_start": {"attackers": 96.8 / 3, "defenders": 96.8 * 2 / 3, "tie": 3.2},
    "redesigned/paper_start": {"attackers": 45.3, "defenders": 31.5, "tie": 23.2},
    "redesigned/changed_start": {"attackers": 53.3, "defenders": 45.3, "tie": None},
}
TRAINING_START = "paper_start"  # the test from the start the drones were trained from


# --- reading ---------------------------------------------------------------------------------


def _seeds(out: Path, variant: str) -> list[int]:
    return seeds_in(out / "results", f"{variant}-")


def _results(out: Path, variant: str, seed: int) -> dict[str, Any]:
    data = json.loads((out / "results" / f"{variant}-seed{seed}.json").read_text())
    algorithm = next(iter(data["algorithms"].values()))
    return {
        name: cell["evaluation"] or algorithm["evaluation"]
        for name, cell in algorithm["scenarios"].items()
    }


def _games(out: Path, variant: str, seed: int) -> list[dict[str, Any]]:
    path = out / "games" / f"{variant}-seed{seed}.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines() if line]


def _rate(record: dict[str, Any], team: str) -> float:
    entry = record["ties"] if team == "tie" else record["wins"][team]
    return 100.0 * float(entry["rate"])


BOOTSTRAP_DRAWS = 2000


def _mean_interval(
    values: list[float], games: list[int] | None = None
) -> tuple[float, float, float]:
    """The mean over seeds of each seed's rate [%] and its 95 % two-level percentile bootstrap:
    resample the seeds, then each drawn seed's games (binomially at its rate); ``games``: the
    games behind each rate (none: the seeds alone). One seed: no interval."""
    mean = fmean(values)
    if len(values) < 2:
        return mean, math.nan, math.nan
    draws = _bootstrap(values, games)
    low, high = np.percentile(draws, [2.5, 97.5])
    return mean, float(low), float(high)


def _bootstrap(values: list[float], games: list[int] | None) -> np.ndarray:
    """``BOOTSTRAP_DRAWS`` bootstrap means [%] (a fixed seed: the report renders identically)."""
    rng = np.random.default_rng(2024)
    rates = np.asarray(values) / 100.0
    picks = rng.integers(0, len(rates), size=(BOOTSTRAP_DRAWS, len(rates)))
    drawn = rates[picks]
    if games is not None:
        n = np.asarray(games)[picks]
        drawn = rng.binomial(n, drawn) / n
    return np.asarray(100.0 * drawn.mean(axis=1))


# --- tables ----------------------------------------------------------------------------------


def outcome_rows(out: Path) -> list[dict[str, Any]]:
    """Per variant and test scenario: each side's win rate and the tie rate over the seeds."""
    rows = []
    for variant in ALL:
        seeds = _seeds(out, variant)
        if not seeds:
            continue
        per_seed = {s: _results(out, variant, s) for s in seeds}
        order = sorted(per_seed[seeds[0]], key=lambda name: name != TRAINING_START)
        for scenario in order:
            row: dict[str, Any] = {"variant": variant, "scenario": scenario, "seeds": seeds}
            for team in ("attackers", "defenders", "tie"):
                values = [_rate(per_seed[s][scenario], team) for s in seeds]
                intervals = [
                    [100 * x for x in (per_seed[s][scenario]["ties"] if team == "tie" else
                                       per_seed[s][scenario]["wins"][team])["interval"]]
                    for s in seeds
                ]  # fmt: skip
                games = [int(per_seed[s][scenario]["episodes"]) for s in seeds]
                row[team] = {"per_seed": values, "wilson": intervals, "games": games,
                             "mean_interval": _mean_interval(values, games)}  # fmt: skip
            row["games"] = [per_seed[s][scenario]["episodes"] for s in seeds]
            outcomes: dict[str, int] = {}
            for s in seeds:
                for name, count in per_seed[s][scenario]["outcomes"].items():
                    outcomes[name] = outcomes.get(name, 0) + int(count)
            row["outcomes"] = outcomes
            row["mean_length"] = fmean(per_seed[s][scenario]["mean_length"] for s in seeds)
            rows.append(row)
    return rows


def training_rows(out: Path) -> list[dict[str, Any]]:
    """Per variant: the outcome rates of the training games (all, and the last 100)."""
    rows = []
    for variant in ALL:
        seeds = _seeds(out, variant)
        if not seeds:
            continue
        row: dict[str, Any] = {"variant": variant}
        for part, take in (("all", slice(None)), ("last_100", slice(-100, None))):
            rates: dict[str, list[float]] = {t: [] for t in ("attackers", "defenders", "tie")}
            for s in seeds:
                games = _games(out, variant, s)[take]
                for team in rates:
                    rates[team].append(100 * sum(g["winner"] == team for g in games) / len(games))
            counts = [len(_games(out, variant, s)[take]) for s in seeds]
            row[part] = {t: _mean_interval(v, counts) for t, v in rates.items()}
        row["games"] = [len(_games(out, variant, s)) for s in seeds]
        row["random_games"] = [_random_games(_games(out, variant, s)) for s in seeds]
        rows.append(row)
    return rows


def _random_games(games: list[dict[str, Any]], learning_starts: int = 10_000) -> int:
    """Games finished before the replay buffer held a batch (random actions only)."""
    steps, count = 0, 0
    for game in games:
        steps += game["length"]
        if steps > learning_starts:
            break
        count += 1
    return count


def _pct(x: float) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.1f}"


def _cell(entry: dict[str, Any]) -> str:
    mean, low, high = entry["mean_interval"]
    seeds = ", ".join(f"{v:.1f}" for v in entry["per_seed"])
    return f"**{mean:.1f}** [{_pct(low)}, {_pct(high)}] ({seeds})"


def outcome_table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| variant | test start | attacker wins % | defender wins % | ties % | paper (A / D / tie) % |",
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        start = TRAINING_START if row["scenario"] == "evaluation" else row["scenario"]
        paper = PAPER.get(f"{row['variant']}/{start}")
        quoted = (" / ".join(_pct(paper[t]) for t in ("attackers", "defenders", "tie"))
                  if paper else "-")  # fmt: skip
        lines.append(
            f"| {row['variant']} | {row['scenario']} | {_cell(row['attackers'])} | "
            f"{_cell(row['defenders'])} | {_cell(row['tie'])} | {quoted} |"
        )
    return "\n".join(lines)


def outcome_breakdown(rows: list[dict[str, Any]]) -> str:
    names = sorted({n for row in rows for n in row["outcomes"]})
    lines = ["| variant | test start | games | " + " | ".join(names) + " | mean length [decisions] |",
             "|---|---|---|" + "---|" * len(names) + "---|"]  # fmt: skip
    for row in rows:
        counts = " | ".join(str(row["outcomes"].get(n, 0)) for n in names)
        lines.append(f"| {row['variant']} | {row['scenario']} | {sum(row['games'])} | {counts} | "
                     f"{row['mean_length']:.1f} |")  # fmt: skip
    return "\n".join(lines)


def training_table(rows: list[dict[str, Any]]) -> str:
    lines = ["| variant | games | random-action games | part | attacker wins % | defender wins % | ties % |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for row in rows:
        for part in ("all", "last_100"):
            cells = " | ".join(
                f"{m:.1f} [{_pct(lo)}, {_pct(hi)}]"
                for m, lo, hi in (row[part][t] for t in ("attackers", "defenders", "tie"))
            )
            lines.append(f"| {row['variant']} | {row['games']} | {row['random_games']} | "
                         f"{part.replace('_', ' ')} | {cells} |")  # fmt: skip
    return "\n".join(lines)


def term_rows(out: Path, variants: tuple[str, ...]) -> list[dict[str, Any]]:
    """Per variant and drone: each reward term's mean value per decision over the last 100
    training games (pooled over the seeds), and the share of those games that end by landing."""
    rows = []
    for variant in variants:
        games = [g for s in _seeds(out, variant) for g in _games(out, variant, s)[-100:]]
        if not games or "terms" not in games[0]:
            continue
        decisions = sum(g["length"] for g in games)
        for agent in ("attacker", "defender"):
            names = list(games[0]["terms"][agent])
            rows.append({
                "variant": variant, "agent": agent,
                "per_decision": {t: sum(g["terms"][agent][t] for g in games) / decisions
                                 for t in names},
                "return": fmean(g["returns"][agent] for g in games),
                "length": decisions / len(games),
                "landed": sum(g["outcome"] == f"{agent}_landed" for g in games) / len(games),
            })  # fmt: skip
    return rows


def term_table(rows: list[dict[str, Any]]) -> str:
    names = list(dict.fromkeys(t for r in rows for t in r["per_decision"]))
    lines = ["| variant | drone | " + " | ".join(names) + " | return per game | decisions per game | games it ends by landing |",
             "|---|---|" + "---|" * len(names) + "---|---|---|"]  # fmt: skip
    for r in rows:
        cells = " | ".join(f"{r['per_decision'].get(t, 0.0):+.2f}" for t in names)
        lines.append(f"| {r['variant']} | {r['agent']} | {cells} | {r['return']:.0f} | "
                     f"{r['length']:.1f} | {100 * r['landed']:.0f} % |")  # fmt: skip
    return "\n".join(lines)


def redesign_effect(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The target's comparison: redesigned minus original from the training start, per side,
    with a 95 % interval from independent two-level bootstraps of the two variants."""
    by = {r["variant"]: r for r in rows if r["variant"] in VARIANTS and r["scenario"] in
          (TRAINING_START, "evaluation")}  # fmt: skip
    if set(by) != set(VARIANTS):
        return {}
    effect = {}
    for team in ("attackers", "defenders", "tie"):
        a, b = by["original"][team], by["redesigned"][team]
        if min(len(a["per_seed"]), len(b["per_seed"])) < 2:
            continue
        diff = fmean(b["per_seed"]) - fmean(a["per_seed"])
        draws = _bootstrap(b["per_seed"], b["games"]) - _bootstrap(a["per_seed"], a["games"])
        low, high = np.percentile(draws, [2.5, 97.5])
        effect[team] = {"difference": diff, "interval": [float(low), float(high)]}
    return effect


# --- plots -----------------------------------------------------------------------------------


def learning_curves(out: Path, plots: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(VARIANTS), 2, figsize=(11, 7), sharex=True, squeeze=False)
    colours = {"attacker": "tab:red", "defender": "tab:green"}
    for r, variant in enumerate(VARIANTS):
        for c, agent in enumerate(("attacker", "defender")):
            ax = axes[r][c]
            for k, seed in enumerate(_seeds(out, variant)):
                returns = np.array([g["returns"][agent] for g in _games(out, variant, seed)])
                blocks = len(returns) // WINDOW
                chunks = returns[: blocks * WINDOW].reshape(blocks, WINDOW)
                x = (np.arange(blocks) + 1) * WINDOW
                mean, std = chunks.mean(axis=1), chunks.std(axis=1)
                alpha = 1.0 if k == 0 else 0.45
                ax.plot(x, mean, color="black" if k == 0 else "grey", lw=1.2, alpha=alpha,
                        label=f"seed {seed}")  # fmt: skip
                if k == 0:
                    ax.fill_between(x, mean - std, mean + std, color=colours[agent], alpha=0.3,
                                    label="seed 0: ± 1 std")  # fmt: skip
            ax.set_title(f"{variant}: {agent}")
            ax.set_ylabel("return per game (mean of 10)")
            ax.grid(alpha=0.3)
            if r == len(VARIANTS) - 1:
                ax.set_xlabel("training game")
            if r == 0 and c == 0:
                ax.legend(fontsize=7)
    fig.tight_layout()
    path = plots / "learning_curves.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def trajectory_plots(out: Path, plots: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    found = json.loads((out / "trajectories.json").read_text())
    paths = []
    colours = {"attacker": "tab:red", "defender": "tab:green"}
    for variant, scenarios in found.items():
        for scenario, games in scenarios.items():
            fig = plt.figure(figsize=(4.2 * len(games), 4.2))
            for i, game in enumerate(games):
                ax = fig.add_subplot(1, len(games), i + 1, projection="3d")
                for agent, points in game["paths"].items():
                    p = np.array(points)
                    ax.plot(p[:, 0], p[:, 1], p[:, 2], color=colours.get(agent, "blue"), lw=1.2,
                            label=agent)  # fmt: skip
                    ax.scatter(*p[0], color=colours.get(agent, "blue"), marker="o", s=15)
                    ax.scatter(*p[-1], color=colours.get(agent, "blue"), marker="x", s=25)
                ax.scatter(*game["target"], color="gold", marker="*", s=80, label="flag")
                ax.set_title(f"{game['outcome']} ({game['length']} decisions)", fontsize=8)
                ax.set_xlabel("x [m]")
                ax.set_ylabel("y [m]")
                ax.set_zlabel("height [m]")
                if i == 0:
                    ax.legend(fontsize=7)
            fig.suptitle(f"{variant}, {scenario}: test games of seed 0 (o start, x end)")
            fig.tight_layout()
            path = plots / f"trajectories_{variant}_{scenario}.png"
            fig.savefig(path, dpi=100)
            plt.close(fig)
            paths.append(path)
    return paths


# --- the README --------------------------------------------------------------------------------

COMPARISON = """\
| | paper | ours | why |
|---|---|---|---|
| simulator | AirSim 1.8.1 + Unreal Engine, DJI Inspire model, NED frame | uavspec batched point masses, z up | a spec toolkit's analytic dynamics; the paper's minus signs are lost in print, so heights are read as heights above the ground |
| dynamics | AirSim's built-in quadrotor flying velocity commands | a point mass tracking a world-frame velocity set-point per axis (first order, gain 4/s, at most 8 m/s^2, no drag) | AirSim's controller is not given; this keeps "the global speed is controlled by commands" and makes accelerations (states 15-17, Eq. 34) finite and smooth |
| actions | velocity commands x, y, z in [-1, 1], tanh-squashed | the same in m/s; a 4th channel (yaw rate) is locked at 0 and ignored | the point mass has a yaw channel; locked channels stay in the action space |
| decision period | not given | 0.5 s (100 decisions in 50 s) | our choice; gamma 0.9 then looks about 5 s ahead |
| start | defender (0, 0, 15), attacker (20, 20, 15), flag (10, 10, 10) | the same, heights above the ground | signs lost in print |
| Table 1 | defender: within 0.5 m of the attacker on every axis, attacker > 40 m from the flag, attacker lands (< 1 m); attacker: within 0.5 m of the flag on every axis, defender lands; 50 s: overtime | the same conditions as spec outcomes, tested in that order at every physics step (0.05 s) | the order decides a step where two hold; the paper does not give one |
| observation (17) | raw AirSim values | the same 17 quantities scaled to order 1 (positions / 10 m, velocities / 1 m/s, time / 50 s, accelerations / 4 m/s^2); the end code is 0 in every state a drone acts in | normalisation; state 13 is only non-zero in a terminal state |
| Eqs. 24-27 | garbled ("exp 1 P_i 1") | exp(1/max(\\|P_i\\|, 0.5)) - 1 (rewards) and -exp(1/max(\\|P_i\\|, 0.5)) (penalties) | our reading (spec comments); the floor keeps the reward finite where two drones share a coordinate (both start at 15 m) |
| Eqs. 28-31 | +-5 / +-3 per axis by the sign of P_i V_i | the same (axis_closing) | |
| Eq. 32 | crash -100, win +100, fail -100, overtime -50 | team_outcome: win +100, loss -100, tie -50 (a drone that lands loses the game: -100 as a crash) | |
| Eq. 34 | -0.1 sum \\|A_i\\| | the same, from the velocity change over the last decision | |
| Eqs. 37-40 | -sum P_AT + sum P_DA (attacker), -sum P_DA + sum P_AT (defender) | the same with \\|P_i\\| (axis_distance) | the bars are lost in print; a signed sum would reward any one side |
| algorithm | SAC with a value network (SAC v1), twin Q, one per drone, trained together | the same (`value_network: true`, independent learners) | |
| hyperparameters | Adam 5e-4, gamma 0.9, batch 10,000, rewards x10, random actions until the buffer holds a batch | the same, but batches of 1,024; random actions for the first 10,000 transitions of each drone (the paper's batch) | an update's cost grows with the batch: at 10,000 the 30-minute budget leaves too few updates for the critics to fit; 1,024 allows 2 updates per 4 transitions |
| not given | alpha, tau, buffer, network sizes, update ratio | alpha 1 (fixed, SAC v1), tau 0.005, buffer 1e6, 2 x 64 ReLU, 2 gradient steps per 4 transitions per drone, 4 games at once | 2 x 64 and the update ratio fit the 30-minute budget on 2 cores (SAC v1 used 2 x 256) |
| Eq. 33 | R_t = -duration | the step's duration, -0.5 s, charged every decision (a game's total: minus its duration) | the other reading, minus the elapsed time every decision, is the ablation below: it makes ending a game early pay |
| training | 500 games, one run | 500 games, 3 seeds | several training seeds |
| test | "500 games were tested" (after training) | 500 games of each trained pair, actions sampled from the policies | from a fixed start mean actions would play one game 500 times; SAC acts by sampling |
| changed start | printed as (20, 20, 15) and (10, 10, 10), the old values | attacker (-20, 20, 15), flag (-10, 10, 10): the x coordinates mirrored | a sign lost in print is the simplest reading; every distance of the start is the old one |
"""


def reading(
    rows: list[dict[str, Any]], terms: list[dict[str, Any]], training: list[dict[str, Any]]
) -> list[str]:
    """What the tables say, in sentences whose every number is read from the tables' rows."""
    start = {r["variant"]: r for r in rows if r["scenario"] in (TRAINING_START, "evaluation")}
    if not set(VARIANTS) <= set(start):
        return []
    out = []
    random_games = "-".join(
        str(n) for n in sorted({n for r in training if r["variant"] in VARIANTS
                                for n in (min(r["random_games"]), max(r["random_games"]))})
    )  # fmt: skip
    paid = next(t["per_decision"]["dis_DA"] for t in terms
                if t["variant"] == "redesigned" and t["agent"] == "attacker")  # fmt: skip
    spread = {v: (min(start[v]["defenders"]["per_seed"]), max(start[v]["defenders"]["per_seed"]))
              for v in VARIANTS}  # fmt: skip
    runs = [(v, k, d) for v in VARIANTS for k, d in enumerate(start[v]["defenders"]["per_seed"])]
    defended = [f"{v} seed {k}" for v, k, d in runs if d > 50]
    attacked = sum(a > 50 for v in VARIANTS for a in start[v]["attackers"]["per_seed"])
    out.append(
        "**Reading.** The seeds disagree more than the reward designs do: from the training "
        f"start the defender wins {spread['original'][0]:.1f}-{spread['original'][1]:.1f} % of "
        f"the test games across the original's seeds and {spread['redesigned'][0]:.1f}-"
        f"{spread['redesigned'][1]:.1f} % across the redesign's. The attacker wins most test "
        f"games in {attacked} of the {len(runs)} runs; the defender in "
        f"{len(defended)} ({', '.join(defended) or 'none'}). Both drones fly at the same speed "
        "and the flag is as far from each on every axis, but the attacker's terms point it at a "
        "fixed flag from the first decision, while an interception needs the defender within "
        f"0.5 m on every axis of a moving drone; 500 games ({random_games} of them with random "
        "actions) rarely teach it that (the paper makes the same remark about the fixed flag, "
        "Section 6)."
    )
    tie = {v: fmean(start[v]["tie"]["per_seed"]) for v in VARIANTS}
    out.append(
        f"Ties rise with the redesign ({tie['original']:.1f} % -> {tie['redesigned']:.1f} %), as "
        "in the paper: its attacker is paid sum |P_DA| for its distance from the defender (the "
        f"`dis_DA` column below: {paid:+.1f} per decision), so playing on until the time limit "
        "pays it, where the original's -exp(1/|P_DA|) charged it for every decision near the "
        "defender."
    )
    ablation = next((r for r in rows if r["variant"] in ABLATIONS), None)
    if ablation is not None:
        landed = ablation["outcomes"].get("defender_landed", 0) / sum(ablation["games"])
        out.append(
            "Read as minus the elapsed time at every decision (the ablation), Eq. 33 makes "
            f"ending a game pay: the defender ends {100 * landed:.0f} % of its test games by "
            "landing, a loss of -100 that costs less than playing on."
        )
    return out


def render(out: Path) -> str:
    rows, training = outcome_rows(out), training_rows(out)
    terms = term_rows(out, ALL)
    effect = redesign_effect(rows)
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    curves = learning_curves(out, plots)
    trajectories = trajectory_plots(out, plots) if (out / "trajectories.json").exists() else []
    timing = json.loads((out / "timing.json").read_text()) if (out / "timing.json").exists() else {}
    summary = {"outcomes": rows, "training": training, "terms": terms, "redesign_effect": effect,
               "timing": timing}  # fmt: skip
    (out / "summary.json").write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    seeds = sorted({s for r in rows for s in r["seeds"]})
    lines = [
        "# Chen et al. (2024), attacker/defender capture the flag, in uavspec",
        "",
        "Chen, Huang & Shen, *Application of Deep Reinforcement Learning to Defense and Intrusion "
        "Strategies Using Unmanned Aerial Vehicles in a Versus Game*, Drones 8(8):365, 2024. "
        "Two drones, each with its own SAC v1, learn at the same time: the attacker to reach "
        "the flag, the defender to intercept it. Specs: `specs/chen2024/original.yaml` (the "
        "first rewards, Eqs. 24-36), `redesigned.yaml` (Eqs. 37-40, retrained from scratch), "
        "`changed_start.yaml` (the redesigned drones tested from another start).",
        "",
        "Rerun everything: `make chen2024` (`runners/chen2024.py`: 2 reward designs x "
        f"{len(seeds)} seeds with `uavspec run`, 2 at a time, then this report; "
        "`runners/chen2024_report.py` renders it again from the committed files).",
    ]
    if timing.get("study_wall_s"):
        lines.append(
            f"The last full run took **{timing['study_wall_s'] / 60:.1f} min** with "
            f"{timing.get('jobs', '?')} jobs; one training run: "
            + ", ".join(f"{k} {v / 60:.1f} min" for k, v in sorted(timing["runs"].items()))
            + "."
        )
    lines += [
        "",
        "## The final test: 500 games per trained pair",
        "",
        f"Rates in %: **mean over the {len(seeds)} training seeds** [95 % two-level bootstrap: "
        "the seeds resampled, then each seed's 500 games] (each seed's rate, in seed order; "
        "each has a Wilson interval over its games in `summary.json`). Games of one trained "
        "pair are independent draws (sampled actions); the training seeds are what the results "
        "vary with most. `evaluation` (original) and `paper_start` (redesigned) are the start "
        "the drones were trained from. The paper's numbers are one run.",
        "",
        outcome_table(rows),
        "",
        "How the games ended (summed over the seeds):",
        "",
        outcome_breakdown(rows),
        "",
    ]
    if effect:
        up = {t: effect[t]["interval"][0] > 0 for t in effect}
        lines += [
            "## Does the redesign move the outcomes the way the paper reports?",
            "",
            "The paper: attacker wins up (about 32 % -> 45.3 %), ties up (3.2 % -> 23.2 %), "
            "defender wins down. Ours, redesigned minus original on the training start "
            "[95 % interval: the two variants' bootstraps]:",
            "",
            "| | difference [points] | interval | the paper's direction holds |",
            "|---|---|---|---|",
        ]
        wanted = {"attackers": "up", "tie": "up", "defenders": "down"}
        for team, entry in effect.items():
            low, high = entry["interval"]
            holds = (low > 0) if wanted[team] == "up" else (high < 0)
            verdict = "yes" if holds else ("no (interval includes 0)" if low <= 0 <= high
                                           else "no (the other way)")  # fmt: skip
            label = {"attackers": "attacker wins", "defenders": "defender wins", "tie": "ties"}[
                team
            ]
            lines.append(f"| {label} ({wanted[team]}) | {entry['difference']:+.1f} | "
                         f"[{low:+.1f}, {high:+.1f}] | {verdict} |")  # fmt: skip
        del up
        for sentence in reading(rows, terms, training):
            lines += ["", sentence]
        lines.append("")
    lines += [
        "## What the drones are paid for",
        "",
        "Each reward term's mean value per decision over the last 100 training games (pooled "
        "over the seeds; unscaled, before SAC's x10), each drone's mean return per game, the "
        "games' mean length and the share of games that ended by that drone landing. With "
        "gamma 0.9 per 0.5 s decision a drone looks about 5 s ahead: the +-100 of the game's "
        "end weighs little against terms of several units per decision until the end is near, "
        "and a drone whose terms sum to less than about -10 per decision is better off ending "
        "the game (a loss: -100) than playing on.",
        "",
        term_table(terms),
        "",
        "## Training games",
        "",
        "The outcomes of the 500 training games of each run (the first games are played with "
        "random actions until each drone's buffer holds a batch of 10,000 transitions), mean "
        "over the seeds [two-level bootstrap]:",
        "",
        training_table(training),
        "",
        "## Learning curves (as the paper's Figures 7 and 14)",
        "",
        "Each drone's return per training game, mean of each 10 games; the band is ± 1 standard "
        "deviation within the 10 games of seed 0, the grey lines the other seeds. Our returns "
        "are in reward units (the paper maps its curves to [-1, 1]).",
        "",
        f"![learning curves](plots/{curves.name})",
        "",
    ]
    if trajectories:
        lines += ["## Trajectories", "",
                  "Test games of the seed-0 drones (attacker red, defender green, flag gold):",
                  ""]  # fmt: skip
        lines += [f"![{p.stem}](plots/{p.name})" for p in trajectories]
        lines.append("")
    lines += [
        "## The paper beside ours",
        "",
        COMPARISON,
        "## Files",
        "",
        "- `results/VARIANT-seedS.json`: the run's results.json (its final test per scenario).",
        "- `games/VARIANT-seedS.jsonl`: every training game (outcome, winner, length, returns).",
        "- `checkpoints/VARIANT-seedS.pt`: both drones' policies; replay them with "
        "`uavspec evaluate reports/chen2024/checkpoints/redesigned-seed0.pt "
        "specs/chen2024/changed_start.yaml --stochastic --episodes 500`.",
        "- `trajectories.json`, `timing.json`, `summary.json`; `plots/`.",
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "chen2024")
    args = p.parse_args()
    (args.out / "README.md").write_text(render(args.out), encoding="utf-8")
    print(f"wrote {args.out / 'README.md'}")


if __name__ == "__main__":
    main()
