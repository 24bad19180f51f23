"""Render ``reports/song2023/README.md`` and its plots from the committed files alone.

Reads, in ``--out``: ``results/VARIANT-seedS.json`` (each run's results.json with its per-game
panel test, its tests against each rule and its learning curve against the rules),
``rules.json`` (the two rule algorithms against the panel), ``league.json``, ``archives/`` and
``timing.json`` (``runners/song2023.py`` writes them all). Every number of ours in the README
is read from those files; the paper's are quoted from its Table 2 (``PAPER``). Writes
``README.md``, ``summary.json`` (the tables' numbers) and ``plots/``.

Usage: python runners/song2023_report.py [--out DIR]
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
RESAMPLES = 2000  # bootstrap resamples of every interval (seed 0: the report renders identically)
VARIANTS = (
    "pbdb",
    "pb2n",
    "db2n",
    "pbdb_clip",
    "latest",
    "uniform",
    "window",
    "scripted",
    "pbdb_scratch",
)
LABELS = {
    "pbdb": "PB-n+DB-n", "pb2n": "PB-2n", "db2n": "DB-2n", "pbdb_clip": "PB-n+DB-n, clip",
    "latest": "latest", "uniform": "uniform", "window": "window", "scripted": "scripted only",
    "pbdb_scratch": "PB-n+DB-n, scratch",
    "air_to_air_cooperative": "air-to-air coop. rule", "joint_air_defence": "joint air-def. rule",
    "pretrained": "cloned (BC)",
}  # fmt: skip
RULES = ("air_to_air_cooperative", "joint_air_defence")
FIELDS = ("fighters_lost", "ships_lost", "units_destroyed", "ships_destroyed", "score", "win")
ROW_NAMES = {
    "fighters_lost": "Loss of fighters", "ships_lost": "Loss of ships",
    "units_destroyed": "Units destroyed", "ships_destroyed": "Ships destroyed",
    "score": "Score", "win": "Win rate / %",
}  # fmt: skip

# Song et al. (2023), Table 2: means over 1000 games against 50 rule algorithms, per column:
# the two rule algorithms, the agent (PB-n + DB-n), PB-2n and DB-2n.
PAPER: dict[str, dict[str, float]] = {
    "air_to_air_cooperative": {"fighters_lost": 2.60, "ships_lost": 0.21, "units_destroyed": 13.48, "ships_destroyed": 0.00, "score": 1125.29, "win": 79},
    "joint_air_defence": {"fighters_lost": 3.59, "ships_lost": 1.02, "units_destroyed": 9.06, "ships_destroyed": 0.00, "score": -1082.67, "win": 0},
    "pbdb": {"fighters_lost": 3.30, "ships_lost": 0.01, "units_destroyed": 15.37, "ships_destroyed": 0.96, "score": 3428.58, "win": 97},
    "pb2n": {"fighters_lost": 3.50, "ships_lost": 0.05, "units_destroyed": 15.12, "ships_destroyed": 0.60, "score": 2884.82, "win": 90},
    "db2n": {"fighters_lost": 3.59, "ships_lost": 0.12, "units_destroyed": 13.90, "ships_destroyed": 0.40, "score": 1421.53, "win": 84},
}  # fmt: skip
CURVE_LEVEL = 0.5  # "a given win rate" of the cloning claim: against the two rules, draws half


def _load(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


def seeds_of(out: Path, variant: str) -> list[int]:
    return seeds_in(out / "results", f"{variant}-")


def record(out: Path, variant: str, seed: int) -> dict[str, Any]:
    return _load(out / "results" / f"{variant}-seed{seed}.json")


def variants_in(out: Path) -> list[str]:
    return [v for v in VARIANTS if seeds_of(out, v)]


def panel_groups(out: Path, variant: str, field: str) -> list[list[float]]:
    """Per seed: the per-game values of ``field`` against the panel (``won``: strict wins)."""
    groups = []
    for seed in seeds_of(out, variant):
        games = record(out, variant, seed)["test_games_per_game"]
        groups.append(_field(games, field))
    return groups


def _field(games: dict[str, Any], field: str) -> list[float]:
    if field == "won":
        return [1.0 if w == 1.0 else 0.0 for w in games["win"]]
    if field == "drawn":
        return [1.0 if w == 0.5 else 0.0 for w in games["win"]]
    return [float(x) for x in games[field]]


def rule_groups(out: Path, rule: str, field: str) -> list[list[float]]:
    return [_field(_load(out / "rules.json")[rule], field)]


def _interval(groups: list[list[float]]) -> tuple[float, float, float]:
    return mean_interval(groups, resamples=RESAMPLES, seed=0)


def _verdict(low: float, high: float) -> str:
    return "holds" if low > 0 else "reversed" if high < 0 else "not shown"


def table_cells(out: Path) -> dict[str, dict[str, Any]]:
    """Column -> Table 2's rows (means) plus the strict win rate with its interval."""
    cells: dict[str, dict[str, Any]] = {}
    columns: list[tuple[str, Any]] = [(r, lambda f, r=r: rule_groups(out, r, f)) for r in RULES]
    columns += [(v, lambda f, v=v: panel_groups(out, v, f)) for v in variants_in(out)]
    for name, groups in columns:
        cell = {f: fmean(fmean(g) for g in groups(f)) for f in FIELDS if f != "win"}
        mean, low, high = _interval(groups("won"))
        cell.update(
            won=mean, won_interval=[low, high], drawn=fmean(fmean(g) for g in groups("drawn"))
        )
        cell["games"] = sum(len(g) for g in groups("won"))
        cells[name] = cell
    return cells


def _n(x: float, digits: int = 2) -> str:
    return f"{x:.{digits}f}".replace("-", "−")


def main_table(cells: dict[str, dict[str, Any]]) -> str:
    names = list(cells)
    head = "| | " + " | ".join(LABELS[n] for n in names) + " |"
    rows = [head, "|---" * (len(names) + 1) + "|"]
    for field in FIELDS:
        ours = []
        for n in names:
            if field == "win":
                c = cells[n]
                text = f"{100 * c['won']:.1f} [{100 * c['won_interval'][0]:.1f}, {100 * c['won_interval'][1]:.1f}]"
            else:
                text = _n(cells[n][field], 1 if field == "score" else 2)
            paper = PAPER.get(n, {}).get(field)
            if paper is not None:
                text += f" ({_n(paper, 0 if field == 'win' else 2)})"
            ours.append(text)
        rows.append(f"| {ROW_NAMES[field]} | " + " | ".join(ours) + " |")
    rows.append(
        "| Draws / % | " + " | ".join(f"{100 * cells[n]['drawn']:.1f}" for n in names) + " |"
    )
    rows.append("| Test games | " + " | ".join(str(cells[n]["games"]) for n in names) + " |")
    return "\n".join(rows)


def ordering_rows(out: Path, league: dict[str, Any]) -> list[dict[str, Any]]:
    """The paper's orderings, PB-n+DB-n ≥ PB-2n ≥ DB-2n: in the strict win rate against the
    panel (seeds, then games, resampled) and in Elo (the league's intervals)."""
    rows = []
    elo = league["elo"]
    by_name = {v: k for k, v in league["names"].items()}
    for better, worse in (("pbdb", "pb2n"), ("pb2n", "db2n"), ("pbdb", "db2n")):
        if not (seeds_of(out, better) and seeds_of(out, worse)):
            continue
        diff, low, high = difference_interval(
            panel_groups(out, better, "won"),
            panel_groups(out, worse, "won"),
            resamples=RESAMPLES,
            seed=0,
        )
        a, b = elo["ratings"][by_name[better]], elo["ratings"][by_name[worse]]
        ia, ib = elo["intervals"][by_name[better]], elo["intervals"][by_name[worse]]
        rows.append(
            {
                "better": better, "worse": worse, "difference": diff, "interval": [low, high],
                "verdict": _verdict(low, high), "elo": [a, b], "elo_intervals": [ia, ib],
                "elo_verdict": "holds" if ia[0] > ib[1] else "reversed" if ia[1] < ib[0] else "not shown",
            }
        )  # fmt: skip
    return rows


def rule_rows(out: Path) -> list[dict[str, Any]]:
    """Each learned variant against each rule alone (strict wins, and draws as half; seeds,
    then games, resampled)."""
    rows = []
    for variant in variants_in(out):
        tests = [
            record(out, variant, s)["test_games_per_game"]["versus_rules"]
            for s in seeds_of(out, variant)
        ]
        for rule in RULES:
            won, low, high = _interval([_field(t[rule], "won") for t in tests])
            points, p_low, p_high = _interval([_field(t[rule], "win") for t in tests])
            rows.append(
                {
                    "variant": variant,
                    "rule": rule,
                    "won": won,
                    "interval": [low, high],
                    "points": points,
                    "points_interval": [p_low, p_high],
                    "beats": p_low > 0.5,
                }
            )
    return rows


REGIME = ("pbdb_hot", "pbdb_clip_hot")
"""clip2 and clip at large updates (``runners/song2023.py --regime``), outside the study."""


def clip_rows(out: Path, clip2: str = "pbdb", clip: str = "pbdb_clip") -> dict[str, Any] | None:
    """The variant ``clip`` against ``clip2``, paired by seed: the policy-loss variance (mean
    over rounds of each round's variance over its minibatches) and the win rate."""
    seeds = sorted(set(seeds_of(out, clip2)) & set(seeds_of(out, clip)))
    if not seeds:
        return None
    var = {
        v: [fmean(record(out, v, s)["by_round"]["policy_loss_var"]) for s in seeds]
        for v in (clip2, clip)
    }
    ratios = [c / d for c, d in zip(var[clip], var[clip2], strict=True)]
    dual = [fmean(record(out, clip2, s)["by_round"]["dual_clip_fraction"]) for s in seeds]
    diff, low, high = difference_interval(
        panel_groups(out, clip2, "won"), panel_groups(out, clip, "won"), resamples=RESAMPLES, seed=0
    )
    return {
        "variants": {"clip2": clip2, "clip": clip},
        "seeds": seeds, "variance": {"clip2": var[clip2], "clip": var[clip]}, "ratios": ratios,
        "lower_on_every_seed": all(d < c for c, d in zip(var[clip], var[clip2], strict=True)),
        "dual_clip_fraction": dual, "win_difference": diff, "win_interval": [low, high],
        "win_verdict": _verdict(low, high),
        "win_rates": {"clip2": fmean(map(fmean, panel_groups(out, clip2, "won"))),
                      "clip": fmean(map(fmean, panel_groups(out, clip, "won")))},
    }  # fmt: skip


def curve_of(out: Path, variant: str) -> tuple[list[int], list[float]]:
    """The seed-mean learning curve against the rules: rounds and win rates (draws half)."""
    curves = [record(out, variant, s)["curve"] for s in seeds_of(out, variant)]
    rounds = [p["round"] for p in curves[0]]
    return rounds, [fmean(c[i]["win"] for c in curves) for i in range(len(rounds))]


def first_reaching(rounds: list[int], wins: list[float], level: float) -> int | None:
    return next((r for r, w in zip(rounds, wins, strict=True) if w >= level), None)


def cloning(out: Path) -> dict[str, Any] | None:
    if not (seeds_of(out, "pbdb") and seeds_of(out, "pbdb_scratch")):
        return None
    pretrain = [record(out, "pbdb", s)["pretrain"] for s in seeds_of(out, "pbdb")]
    bc_rounds, bc = curve_of(out, "pbdb")
    sc_rounds, sc = curve_of(out, "pbdb_scratch")
    return {
        "held_out": {k: fmean(p["held_out"][k] for p in pretrain if p["held_out"][k] is not None) for k in ("accuracy/type", "accuracy/unit", "accuracy/target", "accuracy/joint")},
        "versus_teacher": fmean(p["versus_teacher"]["win"] for p in pretrain),
        "samples": fmean(p["samples"] for p in pretrain),
        "bc_curve": [bc_rounds, bc], "scratch_curve": [sc_rounds, sc],
        "bc_reaches": first_reaching(bc_rounds, bc, CURVE_LEVEL),
        "scratch_reaches": first_reaching(sc_rounds, sc, CURVE_LEVEL),
    }  # fmt: skip


def _save(fig: Any, path: Path) -> Path:
    fig.savefig(path, dpi=110, metadata={"Software": None})
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path


def policy_loss_plot(
    out: Path, plots: Path, clip2: str = "pbdb", clip: str = "pbdb_clip", name: str = "policy_loss"
) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not (seeds_of(out, clip2) and seeds_of(out, clip)):
        return None
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for variant, colour in ((clip, "tab:red"), (clip2, "tab:blue")):
        label = "clip" if variant == clip else "clip2 (τ = 3)"
        for k, key in enumerate(("policy_loss", "policy_loss_var")):
            series = np.array(
                [record(out, variant, s)["by_round"][key] for s in seeds_of(out, variant)]
            )
            rounds = np.arange(1, series.shape[1] + 1)
            axes[k].plot(rounds, series.mean(axis=0), color=colour, label=label)
            axes[k].fill_between(
                rounds, series.min(axis=0), series.max(axis=0), color=colour, alpha=0.2
            )
    axes[0].set(
        xlabel="round",
        ylabel="policy loss (mean over minibatches)",
        title="Fig. 4 analogue: policy loss",
    )
    axes[1].set(
        xlabel="round",
        ylabel="variance over minibatches",
        title="policy-loss variance",
        yscale="log",
    )
    axes[0].legend()
    fig.tight_layout()
    return _save(fig, plots / f"{name}.png")


def reward_plot(out: Path, plots: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for variant in variants_in(out):
        style = "-" if variant in ("pbdb", "pb2n", "db2n") else ":"
        series = np.array(
            [record(out, variant, s)["by_round"]["return"] for s in seeds_of(out, variant)]
        )
        axes[0].plot(
            np.arange(1, series.shape[1] + 1), series.mean(axis=0), style, label=LABELS[variant]
        )
        rounds, wins = curve_of(out, variant)
        axes[1].plot(rounds, wins, style, marker=".", label=LABELS[variant])
    axes[0].set(
        xlabel="round",
        ylabel="mean discounted return of the round's steps",
        title="Fig. 5 analogue: training return",
    )
    axes[1].set(
        xlabel="round",
        ylabel="win rate vs the two rules (draws ½)",
        title="learning curve against fixed opponents",
    )
    axes[1].axhline(CURVE_LEVEL, color="grey", lw=0.5)
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return _save(fig, plots / "reward.png")


def league_plot(out: Path, plots: Path, league: dict[str, Any]) -> Path:
    from uavspec.report.league_plot import plot_league

    renamed = dict(league)
    names = [LABELS[league["names"][e]] for e in league["entrants"]]
    mapping = dict(zip(league["entrants"], names, strict=True))
    renamed["entrants"] = names
    renamed["elo"] = {**league["elo"], "ratings": {mapping[k]: v for k, v in league["elo"]["ratings"].items()},
                      "intervals": {mapping[k]: v for k, v in league["elo"]["intervals"].items()}}  # fmt: skip
    path = plots / "league.png"
    plot_league(renamed, path)
    return path


def league_table(league: dict[str, Any]) -> str:
    names = league["names"]
    entrants = league["entrants"]
    elo, matrix = league["elo"], league["matrix"]
    order = sorted(range(len(entrants)), key=lambda i: -elo["ratings"][entrants[i]])
    rows = [
        "| entrant | Elo | 95 % interval | W-D-L | "
        + " | ".join(LABELS[names[entrants[j]]] for j in order)
        + " |"
    ]
    rows.append("|---" * (4 + len(order)) + "|")
    for i in order:
        e = entrants[i]
        w, d, l_ = (sum(matrix[k][i]) for k in ("wins", "draws", "losses"))
        lo, hi = elo["intervals"][e]
        cells = [
            "" if i == j else "-".join(str(matrix[k][i][j]) for k in ("wins", "draws", "losses"))
            for j in order
        ]
        rows.append(
            f"| {LABELS[names[e]]} | {elo['ratings'][e]:.0f} | [{lo:.0f}, {hi:.0f}] | {w}-{d}-{l_} | "
            + " | ".join(cells)
            + " |"
        )
    return "\n".join(rows)


def pool_lines(out: Path) -> list[str]:
    """What the main variant's archives hold, per seed (sizes, and why entries got in)."""
    lines = []
    for seed in seeds_of(out, "pbdb"):
        archive = _load(out / "archives" / f"pbdb-seed{seed}-archive.json")
        history = _load(out / "archives" / f"pbdb-seed{seed}-pool_history.json")
        reasons = [r["reason"] for r in history["rounds"] if r.get("archived")]
        beats = sum(1 for r in reasons if r == "beats pool")
        diverse = sum(1 for r in reasons if r.startswith("more diverse"))
        lines.append(
            f"- seed {seed}: {len(archive['entries'])} entries after {len(history['rounds'])} rounds; "
            f"{beats} archived for beating the whole pool, {diverse} for a higher k than the pool's best; "
            f"final pool: {', '.join(history['rounds'][-1]['pool'])}"
        )
    return lines


def selection_overlap(out: Path) -> dict[str, Any] | None:
    """In the main variant's archives, round by round: how many members the PB-2n and the
    DB-2n pools of the *same* archive would share (of 2n), and the rank correlation of the
    archived models' performance and k. Near-identical pools leave the strategies nothing to
    differ by; a strong correlation makes the two criteria one."""
    from uavspec.selfplay.archive import Archive
    from uavspec.selfplay.pools import diversity_best, performance_best

    seeds = seeds_of(out, "pbdb")
    if not seeds:
        return None
    shared, correlations, sizes = [], [], []
    for seed in seeds:
        entries = Archive.from_json(
            _load(out / "archives" / f"pbdb-seed{seed}-archive.json")
        ).entries
        history = _load(out / "archives" / f"pbdb-seed{seed}-pool_history.json")["rounds"]
        for rnd in history:
            archive = Archive([e for e in entries if e.round < rnd["round"]])
            n = len(rnd["pool"])
            if len(archive) <= n:
                continue  # the whole archive is the pool under every criterion
            pb, db = performance_best(archive, n), diversity_best(archive, n)
            shared.append(len(set(pb) & set(db)) / n)
        learned = [e for e in entries if e.round > 0]
        sizes.append(len(learned))
        if len(learned) >= 3:
            perf = np.argsort(np.argsort([e.performance for e in learned]))
            div = np.argsort(np.argsort([e.diversity for e in learned]))
            correlations.append(float(np.corrcoef(perf, div)[0, 1]))
    return {
        "rounds_compared": len(shared),
        "shared_fraction": fmean(shared) if shared else None,
        "spearman": fmean(correlations) if correlations else None,
        "archived": sizes,
    }


def _variance_rows(pair: dict[str, Any]) -> list[str]:
    """The per-seed policy-loss variances of a clip / clip2 pair (:func:`clip_rows`)."""
    lines = ["| seed | variance, clip | variance, clip2 | clip / clip2 |", "|---|---|---|---|"]
    var = pair["variance"]
    for s, c, d, q in zip(pair["seeds"], var["clip"], var["clip2"], pair["ratios"], strict=True):
        lines.append(f"| {s} | {c:.3g} | {d:.3g} | {q:.2f} |")
    return lines


def _regime_timing(out: Path) -> list[str]:
    path = out / "timing-regime.json"
    if not path.is_file():
        return []
    t = _load(path)
    return [
        f"The six runs took {t['wall_s'] / 60:.1f} min with {t['jobs']} jobs at commit {t['commit']} (`timing-regime.json`)."
    ]


def budget(out: Path) -> dict[str, Any]:
    first = record(out, "pbdb", seeds_of(out, "pbdb")[0])
    timing = _load(out / "timing.json") if (out / "timing.json").is_file() else None
    return {"rounds": first["rounds"], "samples": first["samples"], "timing": timing}


def render(out: Path) -> str:
    plots = out / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    league = _load(out / "league.json")
    cells = table_cells(out)
    orderings = ordering_rows(out, league)
    rules = rule_rows(out)
    clip = clip_rows(out)
    regime = clip_rows(out, *REGIME)
    clone = cloning(out)
    b = budget(out)
    policy_loss_plot(out, plots)
    policy_loss_plot(out, plots, *REGIME, name="policy_loss_large_updates")
    reward_plot(out, plots)
    league_plot(out, plots, league)
    seeds = {v: seeds_of(out, v) for v in variants_in(out)}
    overlap = selection_overlap(out)
    summary = {
        "selection_overlap": overlap,
        "table": cells,
        "orderings": orderings,
        "rules": rules,
        "clip": clip,
        "clip_large_updates": regime,
        "cloning": clone,
        "budget": b,
    }
    (out / "summary.json").write_text(
        json.dumps(summary, indent=1, sort_keys=True) + "\n", encoding="utf-8"
    )
    n_seeds = len(next(iter(seeds.values())))
    lines = [
        "# Song et al. (2023): self-play with opponent pools chosen by performance and diversity",
        "",
        "Rendered by `runners/song2023_report.py` from the files in this folder, which",
        "`runners/song2023.py` (`make song2023`) wrote. Paper: X. Song, S. Feng, Z. Li, et al., *A new",
        "intelligent decision-making method for air-sea joint operation based on deep reinforcement",
        "learning*, Trans. Nanjing Univ. Aero. Astro. 40(1), 2023.",
        "",
        "## What ran",
        "",
        f"- **Variants** ({len(seeds)}), each over {n_seeds} training seeds, one spec each in `specs/song2023/`:",
        "  the paper's three pools with clip2-PPO and cloning (PB-n+DB-n, PB-2n, DB-2n; n = 2), clip",
        "  instead of clip2, cloning left out, and the usual self-play baselines (latest only, uniform",
        "  over the archive, ML-Agents' window with the learner itself half the time, the two rules only).",
        f"- **Budget**: {b['rounds']} rounds of 32 games each, one PPO update per round: {b['samples']:,} decision",
        "  steps of the learner per run (the paper trains about 2000 rounds).",
        "- **Game**: our fleet game (`uavspec.fleet`), 1 carrier, 2 destroyers and 8 fighters a side (4",
        "  air-to-air, 2 air-defence, 2 air-to-surface), a command every 30 s for 30 min (60 decisions).",
        "- **Policy**: masked attention over the 22 units, sequential heads type → unit → target, no LSTM.",
        "- **Cloning**: from the air-to-air cooperative rule, 96 recorded games (20 % held out), 15 epochs.",
        "- **Test**: the final policy against the 50-variant panel of the rule family (`rule_000`..`rule_049`,",
        "  drawn from seed 2023), the games spread evenly over the variants, and against each named rule.",
        "  Win rate = games won (draws shown apart). Intervals: 95 %, resampling seeds, then games.",
    ]
    if b["timing"]:
        t = b["timing"]
        lines.append(
            f"- **Wall time**: {t['wall_s'] / 60:.1f} min of training with {t['jobs']} jobs"
            + (f", on commit {t['commit']}" if t.get("commit") else "")
            + (
                f", then {t['collect_s'] / 60:.1f} min to collect (rules against the panel, the league)."
                if "collect_s" in t
                else "."
            )
        )
    lines += [
        "",
        "## Table 2: against the panel of rule algorithms",
        "",
        "Means per game for red (the tested side); the paper's value in brackets where it has one.",
        "",
        main_table(cells),
        "",
        "## The paper's claims",
        "",
        "| claim | ours | verdict |",
        "|---|---|---|",
    ]
    for row in orderings:
        lo, hi = row["interval"]
        lines.append(
            f"| {LABELS[row['better']]} ≥ {LABELS[row['worse']]} (win rate) | {100 * row['difference']:+.1f} points [{100 * lo:+.1f}, {100 * hi:+.1f}] | {row['verdict']} |"
        )
        (ea, eb), (ia, ib) = row["elo"], row["elo_intervals"]
        lines.append(
            f"| {LABELS[row['better']]} ≥ {LABELS[row['worse']]} (Elo) | {ea:.0f} [{ia[0]:.0f}, {ia[1]:.0f}] vs {eb:.0f} [{ib[0]:.0f}, {ib[1]:.0f}] | {row['elo_verdict']} |"
        )
    beats = [r for r in rules if r["beats"]]
    lines.append(
        f"| every learned policy beats both rules (win rate with draws ½ above 50 %) | {len(beats)} of {len(rules)} variant × rule pairs | {'holds' if len(beats) == len(rules) else 'not shown'} |"
    )
    if clip is not None:
        ratio = fmean(clip["ratios"])
        lo, hi = clip["win_interval"]
        lines.append(
            f"| clip2 has a lower policy-loss variance than clip | clip / clip2 = {ratio:.2f} on average; lower on every seed: {'yes' if clip['lower_on_every_seed'] else 'no'} | {'holds' if clip['lower_on_every_seed'] else 'not shown'} |"
        )
        lines.append(
            f"| ... at no loss of win rate | clip2 − clip {100 * clip['win_difference']:+.1f} points [{100 * lo:+.1f}, {100 * hi:+.1f}] | {'holds' if lo > -0.05 else 'not shown'} (no loss: lower end above −5 points) |"
        )
    if regime is not None:
        ratios = ", ".join(f"{q:.2f}" for q in regime["ratios"])
        lo, hi = regime["win_interval"]
        lower = regime["lower_on_every_seed"]
        lines.append(
            f"| clip2 has a lower policy-loss variance than clip, at large updates (learning rate × 10, 8 epochs) | clip / clip2 = {ratios} (seeds); lower on every seed: {'yes' if lower else 'no'} | {'holds' if lower else 'not shown'} |"
        )
        lines.append(
            f"| ... at no loss of win rate, at large updates | clip2 − clip {100 * regime['win_difference']:+.1f} points [{100 * lo:+.1f}, {100 * hi:+.1f}] | {'holds' if lo > -0.05 else 'not shown'} (no loss: lower end above −5 points) |"
        )
    if clone is not None:
        bc, sc = clone["bc_reaches"], clone["scratch_reaches"]
        sooner = bc is not None and (sc is None or bc < sc)
        lines.append(
            f"| cloning reaches a win rate of {CURVE_LEVEL:.0%} against the rules sooner than scratch | cloned: round {bc if bc is not None else 'never'}; scratch: round {sc if sc is not None else 'never'} | {'holds' if sooner else 'not shown'} |"
        )
    lines += [
        "",
        "### Each variant against each rule alone",
        "",
        "| variant | rule | won / % | win rate, draws ½ / % |",
        "|---|---|---|---|",
    ]
    for r in rules:
        lines.append(
            f"| {LABELS[r['variant']]} | {LABELS[r['rule']]} | {100 * r['won']:.1f} [{100 * r['interval'][0]:.1f}, {100 * r['interval'][1]:.1f}] | {100 * r['points']:.1f} [{100 * r['points_interval'][0]:.1f}, {100 * r['points_interval'][1]:.1f}] |"
        )
    lines += ["", "## The league", "", "A round robin of every variant's seed-0 policy, the cloned policy and the two rules; each",
              f"ordered pair plays {league['games_per_pairing']} games (the same games for every pair), policies sample",
              "their commands. Elo: Bradley-Terry, draws as half wins, percentile bootstrap over each pairing's games.",
              "Cells: row against column over both sides, wins-draws-losses.", "", league_table(league), "",
              "![league](plots/league.png)", ""]  # fmt: skip
    if clip is not None:
        lines += ["## clip and clip2 (Fig. 4)", "",
                  "Per round, the policy loss averaged over the update's minibatches, and its variance over them",
                  "(mean and range over seeds). clip2's bound set the loss of "
                  f"{fmean(clip['dual_clip_fraction']):.2g} of the samples on average (a share, not %).", "",
                  ]  # fmt: skip
        lines += _variance_rows(clip)
        lines += ["", "![policy loss](plots/policy_loss.png)", ""]
    if regime is not None:
        rates = regime["win_rates"]
        lines += ["## clip and clip2 at large updates", "",
                  "The same pair with ten times the learning rate (3e-3) and 8 epochs per round",
                  "(`specs/song2023/pbdb_hot.yaml`, `pbdb_clip_hot.yaml`; `make song2023-regime`, outside the",
                  "study's budget), where the ratios run far: clip2's bound set the loss of "
                  f"{fmean(regime['dual_clip_fraction']):.2g} of the samples on average.",
                  f"Win rate against the panel: clip2 {100 * rates['clip2']:.1f} %, clip {100 * rates['clip']:.1f} % (seed means).",
                  *_regime_timing(out), "",
                  ]  # fmt: skip
        lines += _variance_rows(regime)
        lines += ["", "![policy loss at large updates](plots/policy_loss_large_updates.png)", ""]
    lines += ["## Training (Fig. 5)", "", "![reward](plots/reward.png)", ""]
    if clone is not None:
        h = clone["held_out"]
        lines += [
            "## Behaviour cloning",
            "",
            f"On held-out games of the teacher, the clone's most likely command matches the teacher's type in {100 * h['accuracy/type']:.1f} %",
            f"of the steps, its unit in {100 * h['accuracy/unit']:.1f} %, its target in {100 * h['accuracy/target']:.1f} % and the whole command in",
            f"{100 * h['accuracy/joint']:.1f} % (means over seeds, {clone['samples']:.0f} training steps each). Sampling its commands,",
            f"the clone wins {100 * clone['versus_teacher']:.1f} % of its games against the teacher.",
            "",
        ]
    lines += ["## The pools", "", *pool_lines(out), ""]
    if overlap is not None and overlap["shared_fraction"] is not None:
        lines += [
            f"Do the two criteria pick different opponents? Over {overlap['rounds_compared']} rounds of the",
            "PB-n+DB-n runs whose archive was larger than the pool, the PB-2n and DB-2n pools of the same",
            f"archive would have shared {100 * overlap['shared_fraction']:.0f} % of their members, and the archived models'",
            "performance and k had a rank correlation of "
            + (
                f"{overlap['spearman']:+.2f}"
                if overlap["spearman"] is not None
                else "(too few models)"
            )
            + f" (models archived per seed: {', '.join(map(str, overlap['archived']))}).",
            "",
        ]
    lines += [
              "The same seed gives the same pool history: `tests/selfplay/test_selfplay_loop.py` compares two",
              "runs' archives and histories file for file, and a run resumed after a round with one run",
              "straight through.", ""]  # fmt: skip
    lines += reading(out, cells, orderings, clip, overlap, regime)
    lines += differences()
    return "\n".join(lines) + "\n"


def reading(
    out: Path,
    cells: dict[str, dict[str, Any]],
    orderings: list[dict[str, Any]],
    clip: dict[str, Any] | None,
    overlap: dict[str, Any] | None,
    regime: dict[str, Any] | None = None,
) -> list[str]:
    """What the numbers say about the claims that did not hold, from the numbers."""
    lines = ["## Reading", ""]
    learned = [v for v in variants_in(out)]
    wins = {v: cells[v]["won"] for v in learned}
    spread = fmean(float(np.std([fmean(g) for g in panel_groups(out, v, "won")])) for v in learned)
    if orderings and all(r["verdict"] == "not shown" for r in orderings):
        lines += [
            f"- **The pool orderings are not shown.** Against the panel, the {len(learned)} variants' win rates lie",
            f"  between {100 * min(wins.values()):.1f} % and {100 * max(wins.values()):.1f} %; one variant's seeds differ by"
            f" {100 * spread:.1f} points (standard deviation, mean over variants). So the pool does not change what",
            "  the learner becomes at this budget, baselines included.",
        ]
        if overlap is not None and overlap["shared_fraction"] is not None:
            rounds = budget(out)["rounds"]
            lines += [
                f"  The data show one reason: the main variant's archives hold only {min(overlap['archived'])}-{max(overlap['archived'])} models after",
                f"  {rounds} rounds, and pools of 4 drawn from one archive by performance or by k share",
                f"  {100 * overlap['shared_fraction']:.0f} % of their members, so the strategies mostly play the same opponents.",
                f"  The budget is the other: {rounds} updates from the same clone (all variants but one) leave",
                "  little room for the opponents' differences to compound; the paper trains about 2000 rounds.",
            ]
    if clip is not None and not clip["lower_on_every_seed"]:
        share = fmean(clip["dual_clip_fraction"])
        lines += [
            f"- **clip2's lower variance is not shown.** Its bound τ = 3 set the loss of {share:.2g} of the samples:",
            "  with 2 epochs of 4 minibatches at a learning rate of 3e-4 a ratio rarely exceeds 3, so",
            "  clip and clip2 made nearly the same updates and their variance ratio"
            f" ({fmean(clip['ratios']):.2f}) measures run-to-run noise. The bound can only matter where ratios run far,",
            "  with larger steps or more epochs per round; this budget does not reach that regime.",
        ]
        if regime is not None:
            lo, hi = regime["win_interval"]
            shown = regime["lower_on_every_seed"]
            lines += [
                f"  At large updates (learning rate × 10, 8 epochs) the bound set {fmean(regime['dual_clip_fraction']):.2g} of the losses, and clip's",
                f"  variance was {', '.join(f'{q:.2f}' for q in regime['ratios'])} times clip2's on the seeds ({'lower on every seed' if shown else 'not lower on every seed'});",
                f"  clip2 − clip won {100 * regime['win_difference']:+.1f} points [{100 * lo:+.1f}, {100 * hi:+.1f}] against the panel: the bound steadies the",
                "  updates where they are large, and three seeds cannot tell whether that costs or gains win rate.",
            ]
    lines.append("")
    return lines


def differences() -> list[str]:
    return [
        "## How this differs from the paper",
        "",
        "- **The game is ours.** The paper plays the 4th CICC wargame, whose map, units' numbers, kill",
        "  model, score and win rules it does not give. Ours (`uavspec/fleet/config.py`, every constant",
        "  in YAML) has missiles with range- and aspect-dependent kill probability, SAM zones around",
        "  ships, decoys for the 'avoid' manoeuvre, and a win by sinking the carrier or by score at the",
        "  time limit; no jammers, no rearming, no terrain or map layer. Scores and counts are therefore",
        "  not comparable with the paper's in size, only in direction.",
        "- **Smaller forces and budget.** 8 fighters a side instead of 16 (`specs/song2023/game_full.yaml`",
        "  holds the paper's 16), a command every 30 s, and 40 rounds of 32 games instead of about 2000",
        "  rounds, so that the whole study runs within half an hour on 2 cores (the wall time above).",
        "- **Work units are seeds, not rounds.** A self-play round plays against the pool the rounds",
        "  before it archived, so one seed's rounds run in order; what `--storage` workers share",
        "  (an Optuna study in PostgreSQL or SQLite) is a variant's seeds, one trial per seed.",
        "- **The panel is ours.** The paper tests against 50 rule algorithms it does not describe; ours",
        "  are 50 seeded points of a parameterised rule family whose two named members are our reading",
        "  of the paper's two rule algorithms.",
        "- **The network is smaller** (32-wide, one attention layer, no LSTM, no map encoder or pointer",
        "  network over a map), and only one command per side per decision step.",
        "- **Performance of an archived model** (what PB-n ranks) is its win rate against the two named",
        "  rules in 16 games when it is archived; the paper does not say how it measures performance.",
        "- **Win rates** count won games; the paper does not say how it counts draws. Our draws are",
        "  shown beside.",
        "",
    ]


def main() -> None:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "song2023")
    args = p.parse_args()
    text = render(args.out)
    (args.out / "README.md").write_text(text, encoding="utf-8")
    print(f"wrote {args.out / 'README.md'}")


if __name__ == "__main__":
    main()
