"""The trainer benchmark's pure half: statistics over seeds, and train.json -> train.md + plots.

Every number the Markdown shows is read from (or computed here from) the JSON that
``runners/bench_train.py`` writes, so ``bench_train.py --render-only`` rebuilds the report
without training anything.
"""

from __future__ import annotations

import functools
import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

FRAMEWORKS = ("uavspec", "sb3")
LABELS = {"uavspec": "uavspec PPO", "sb3": "SB3 PPO (rl-zoo3 conventions)"}
LEVEL = 0.95
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 20261214


# --- statistics ------------------------------------------------------------------------------


def _t_cdf(x: float, df: int) -> float:
    """Student t CDF for integer ``df`` in closed form (Abramowitz & Stegun 26.7.3-4, with
    ``θ = atan(x / sqrt(df))``); there is no scipy in the environment."""
    theta = math.atan(abs(x) / math.sqrt(df))
    s, c = math.sin(theta), math.cos(theta)
    if df % 2 == 0:
        term, total = 1.0, 1.0
        for k in range(2, df, 2):  # 1 + 1/2 c² + (1·3)/(2·4) c⁴ + ...
            term *= (k - 1) / k * c * c
            total += term
        inside = s * total
    else:
        term, total = c, c if df > 1 else 0.0
        for k in range(3, df, 2):  # c + 2/3 c³ + (2·4)/(1·3·5) c⁵ + ...
            term *= (k - 1) / k * c * c
            total += term
        inside = 2 / math.pi * (theta + s * total)
    return 0.5 + inside / 2 if x >= 0 else 0.5 - inside / 2


@functools.lru_cache(maxsize=64)
def t_quantile(p: float, df: int) -> float:
    """The ``p`` quantile (0.5 < p < 1) of Student's t with ``df`` degrees of freedom."""
    if not 0.5 < p < 1 or df < 1:
        raise ValueError(f"p must be in (0.5, 1) and df >= 1, but got p={p}, df={df}")
    lo, hi = 0.0, 1.0
    while _t_cdf(hi, df) < p:
        lo, hi = hi, hi * 2
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _t_cdf(mid, df) < p else (lo, mid)
    return (lo + hi) / 2


def t_interval(values: Sequence[float], level: float = LEVEL) -> tuple[float, float, float]:
    """(mean, low, high): the two-sided Student t interval of the mean over independent runs
    (one value per seed); with a single value the interval is that value."""
    x = np.asarray(values, dtype=np.float64)
    mean = float(math.fsum(x) / len(x))
    if len(x) < 2:
        return mean, mean, mean
    half = t_quantile(0.5 + level / 2, len(x) - 1) * float(np.std(x, ddof=1)) / math.sqrt(len(x))
    return mean, mean - half, mean + half


def first_reach(
    checkpoints: Sequence[dict[str, float]], threshold: float
) -> dict[str, float] | None:
    """The first checkpoint whose success rate is at least ``threshold``, or None."""
    for point in checkpoints:
        if point["success"] >= threshold:
            return point
    return None


def bootstrap_ratio(
    numer: Sequence[float], denom: Sequence[float], level: float = LEVEL
) -> tuple[float, float, float]:
    """(ratio of means, low, high): a percentile bootstrap over paired seeds (seed k of both
    frameworks resampled together), seeded, so it is the same every time."""
    a, b = np.asarray(numer, dtype=np.float64), np.asarray(denom, dtype=np.float64)
    if a.shape != b.shape or len(a) == 0:
        raise ValueError(
            f"numer and denom must be paired and non-empty, but got {a.shape}, {b.shape}"
        )
    ratio = float(a.mean() / b.mean())
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    idx = rng.integers(0, len(a), size=(BOOTSTRAP_RESAMPLES, len(a)))
    samples = a[idx].mean(axis=1) / b[idx].mean(axis=1)
    low, high = np.quantile(samples, [(1 - level) / 2, (1 + level) / 2])
    return ratio, float(low), float(high)


def curve(
    runs: Sequence[dict[str, Any]], key: str, bounds: tuple[float, float] | None = None
) -> list[dict[str, float]]:
    """Per checkpoint index: env steps and the t interval over seeds of ``key`` (clipped to
    ``bounds``, e.g. a rate's [0, 1]) and of the training wall-clock ``seconds`` (every seed
    has the same checkpoint steps)."""
    points = []
    for i, first in enumerate(runs[0]["checkpoints"]):
        column = [run["checkpoints"][i] for run in runs]
        if any(point["step"] != first["step"] for point in column):
            raise ValueError(f"checkpoint {i} is at different env steps across seeds")
        s, s_lo, s_hi = t_interval([p[key] for p in column])
        if bounds is not None:
            s_lo, s_hi = max(s_lo, bounds[0]), min(s_hi, bounds[1])
        t, t_lo, t_hi = t_interval([p["seconds"] for p in column])
        points.append(
            {"step": first["step"], "mean": s, "low": s_lo, "high": s_hi}
            | {"seconds": t, "seconds_low": t_lo, "seconds_high": t_hi}
        )
    return points


def summarise(results: dict[str, Any]) -> dict[str, Any]:
    """Curves, time to the success threshold and the wall-clock ratio, from ``results``."""
    threshold = float(results["budget"]["threshold"])
    for ours, theirs in zip(results["runs"]["uavspec"], results["runs"]["sb3"], strict=True):
        marks = [
            [(p["step"], p.get("iterations")) for p in run["checkpoints"]] for run in (ours, theirs)
        ]
        if marks[0] != marks[1]:
            raise ValueError(
                f"seed {ours['seed']}: the frameworks were scored at different (env steps, "
                f"iterations): {marks[0]} vs {marks[1]}"
            )
    out: dict[str, Any] = {"threshold": threshold, "frameworks": {}}
    reach: dict[str, list[dict[str, float] | None]] = {}
    for name in FRAMEWORKS:
        runs = results["runs"][name]
        reach[name] = [first_reach(run["checkpoints"], threshold) for run in runs]
        hits = [r for r in reach[name] if r is not None]
        final = [run["checkpoints"][-1]["success"] for run in runs]
        out["frameworks"][name] = {
            "success": curve(runs, "success", (0.0, 1.0)),
            "return": curve(runs, "return"),
            "seeds_reached": len(hits),
            "steps_to_threshold": list(t_interval([r["step"] for r in hits])) if hits else None,
            "seconds_to_threshold": list(t_interval([r["seconds"] for r in hits]))
            if hits
            else None,
            "final_success": list(t_interval(final)),
            "train_seconds": list(t_interval([run["train_seconds"] for run in runs])),
            "steps_per_second": list(t_interval([run["steps_per_second"] for run in runs])),
        }
    both = [
        (s["seconds"], u["seconds"])
        for u, s in zip(reach["uavspec"], reach["sb3"], strict=True)
        if u is not None and s is not None
    ]
    out["paired_seeds_reached"] = len(both)
    out["seconds_ratio"] = (
        list(bootstrap_ratio([b[0] for b in both], [b[1] for b in both])) if both else None
    )
    steps = [run["steps_per_second"] for run in results["runs"]["uavspec"]]
    sb3_steps = [run["steps_per_second"] for run in results["runs"]["sb3"]]
    out["throughput_ratio"] = list(bootstrap_ratio(steps, sb3_steps))
    return out


# --- rendering -------------------------------------------------------------------------------


def _ci(values: Sequence[float] | None, fmt: str = "{:.2f}", scale: float = 1.0) -> str:
    if values is None:
        return "not reached"
    m, lo, hi = (v * scale for v in values)
    return f"{fmt.format(m)} [{fmt.format(lo)}, {fmt.format(hi)}]"


def _pct(values: Sequence[float] | None) -> str:
    return _ci(values, "{:.0f} %", 100.0)


def _config_rows(configs: dict[str, Any]) -> list[str]:
    rows = ["| setting | uavspec PPO (`PPOConfig`) | SB3 PPO (rl-zoo3 style hyperparameters) |"]
    rows.append("|---|---|---|")
    for setting, ours, theirs in configs["matched"]:
        rows.append(f"| {setting} | `{ours}` | `{theirs}` |")
    return rows


def render_markdown(results: dict[str, Any], summary: dict[str, Any], plots: dict[str, str]) -> str:
    """The whole ``train.md`` from ``results`` (train.json) and its ``summary``."""
    meta, budget, configs = results["meta"], results["budget"], results["configs"]
    machine, full = meta["machine"], meta["full_budget_options"]
    fw = summary["frameworks"]
    pct = f"{summary['threshold']:.0%}"
    lines = [
        "# Trainer benchmark: uavspec PPO vs Stable-Baselines3 PPO, matched settings",
        "",
        f"Written by `{meta['command']}` at commit `{meta['commit']}` on {meta['date']}; "
        f"`{meta['render_command']}` rebuilds this file and the plots from "
        f"`{meta['json']}` without training. Machine: {machine['cpu']}, {machine['cores']} "
        f"cores (1-minute load average {machine.get('load_average_1min')} at the start, "
        f"{meta.get('load_average_1min_end')} at the end: other load slows both, so read the "
        f"ratios), run time {meta['total_wall_seconds'] / 60:.1f} min, torch "
        f"{machine['torch']} with {machine['torch_threads']} thread(s) "
        f"(`OMP_NUM_THREADS={machine['omp_num_threads']}`), Python {machine['python']}, "
        f"stable-baselines3 {machine['sb3']}. Each seed runs both frameworks back to back, so "
        "load drift hits both alike.",
        "",
        *(
            []
            if meta["full_budget"]
            else [
                "**Smoke-test budget, not the benchmark's result**: the full run is "
                "`make bench-train` ("
                + ", ".join(f"{k.replace('_', '-')} {v:,}" for k, v in full.items())
                + ").",
                "",
            ]
        ),
        "## Protocol",
        "",
        f"- Task `{budget['spec']}`; {budget['timesteps']:,} env steps per run (the learning "
        f"rate anneals to 0 over them in both), {len(budget['seeds'])} training seeds "
        f"{budget['seeds']}; seed k gives both frameworks the same training env seed.",
        f"- Checkpoints every {budget['eval_every']:,} env steps, taken *after the update* of "
        "the rollout that reached them (uavspec: the trainer's `on_eval` after an iteration; "
        "SB3: a callback at the start of the next rollout, and once after `learn`), so both are "
        "scored at the same env-step counts with the same number of updates.",
        f"- Each checkpoint: {budget['eval_episodes']} deterministic episodes of uavspec's "
        f"batched evaluator (`evaluate_episodes`) on one env seeded {budget['eval_seed']} for "
        "every framework, seed and checkpoint: the same start and target draws for all. "
        "SB3's policy sees the observations normalised with its `VecNormalize` statistics as "
        "they are at that checkpoint (`normalize_obs`, which does not update them).",
        "- Wall-clock is training time only: evaluation time is measured and subtracted. A "
        "warm-up iteration of each framework, discarded, runs first.",
        f"- Intervals: {LEVEL:.0%} Student t intervals over seeds (success rates clipped to "
        "[0, 100 %]); the wall-clock ratio uses a "
        f"{LEVEL:.0%} percentile bootstrap over paired seeds ({BOOTSTRAP_RESAMPLES:,} "
        "resamples, fixed seed).",
        f"- SB3 env: {configs['sb3_env']}",
        "",
        "## Result",
        "",
        f"| | {LABELS['uavspec']} | {LABELS['sb3']} |",
        "|---|---|---|",
        f"| seeds reaching {pct} | {fw['uavspec']['seeds_reached']}/{len(budget['seeds'])} | "
        f"{fw['sb3']['seeds_reached']}/{len(budget['seeds'])} |",
        f"| env steps to {pct} (seeds that reached it) | "
        f"{_ci(fw['uavspec']['steps_to_threshold'], '{:,.0f}')} | "
        f"{_ci(fw['sb3']['steps_to_threshold'], '{:,.0f}')} |",
        f"| training seconds to {pct} | {_ci(fw['uavspec']['seconds_to_threshold'], '{:.1f}')} | "
        f"{_ci(fw['sb3']['seconds_to_threshold'], '{:.1f}')} |",
        f"| success at {budget['timesteps']:,} steps | {_pct(fw['uavspec']['final_success'])} | "
        f"{_pct(fw['sb3']['final_success'])} |",
        f"| training seconds, whole budget | {_ci(fw['uavspec']['train_seconds'], '{:.1f}')} | "
        f"{_ci(fw['sb3']['train_seconds'], '{:.1f}')} |",
        f"| training env steps/s | {_ci(fw['uavspec']['steps_per_second'], '{:,.0f}')} | "
        f"{_ci(fw['sb3']['steps_per_second'], '{:,.0f}')} |",
        "",
    ]
    ratio = summary["seconds_ratio"]
    if ratio is None:
        lines.append(f"No seed reached {pct} in both frameworks: no wall-clock ratio.")
    else:
        lines.append(
            f"**Wall-clock ratio to {pct} success (SB3 / uavspec): {_ci(ratio)}x**, over the "
            f"{summary['paired_seeds_reached']} seed(s) where both reached it."
        )
    lines += [
        f"Throughput ratio (uavspec / SB3 env steps/s over the whole budget): "
        f"{_ci(summary['throughput_ratio'])}x.",
        "",
        f"![success vs env steps]({plots['steps']})",
        f"![success vs seconds]({plots['seconds']})",
        "",
        f"## Success at each checkpoint (mean [{LEVEL:.0%} t interval] over seeds)",
        "",
        "| env steps | iterations | uavspec success | SB3 success | uavspec seconds | SB3 seconds |",
        "|---|---|---|---|---|---|",
    ]
    marks = results["runs"]["uavspec"][0]["checkpoints"]
    for mark, u, s in zip(marks, fw["uavspec"]["success"], fw["sb3"]["success"], strict=True):
        u_pct = _pct([u["mean"], u["low"], u["high"]])
        s_pct = _pct([s["mean"], s["low"], s["high"]])
        u_sec = _ci([u["seconds"], u["seconds_low"], u["seconds_high"]], "{:.1f}")
        s_sec = _ci([s["seconds"], s["seconds_low"], s["seconds_high"]], "{:.1f}")
        done = mark.get("iterations", "")
        lines.append(f"| {u['step']:,} | {done} | {u_pct} | {s_pct} | {u_sec} | {s_sec} |")
    lines += ["", "## Both configurations", "", *_config_rows(configs), ""]
    for name, title in (("uavspec", "`PPOConfig` as run"), ("sb3", "SB3 hyperparameters as run")):
        lines += [f"{LABELS[name]}, {title}:", "", "```yaml"]
        lines += [f"{key}: {json.dumps(value)}" for key, value in configs[name].items()]
        lines += ["```", ""]
    lines += ["## What still differs (framework internals, not settings)", ""]
    lines += [f"- {item}" for item in configs["differences"]]
    lines.append("")
    return "\n".join(lines)


def plot_curves(summary: dict[str, Any], out_dir: Path) -> dict[str, Path]:
    """Success vs env steps and success vs training seconds, mean with its t band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"steps": out_dir / "train_success_vs_steps.png"}
    paths["seconds"] = out_dir / "train_success_vs_seconds.png"
    for axis, path in paths.items():
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        for name in FRAMEWORKS:
            points = summary["frameworks"][name]["success"]
            x = [p["step" if axis == "steps" else "seconds"] for p in points]
            mean = [100 * p["mean"] for p in points]
            ax.plot(x, mean, marker="o", markersize=3, label=LABELS[name])
            ax.fill_between(
                x, [100 * p["low"] for p in points], [100 * p["high"] for p in points], alpha=0.2
            )
        ax.axhline(100 * summary["threshold"], color="grey", linestyle=":", linewidth=1)
        ax.set_xlabel(
            "env steps" if axis == "steps" else "training wall-clock [s] (mean over seeds)"
        )
        ax.set_ylabel("success [%] (mean, 95 % t band)")
        ax.set_ylim(-2, 102)
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
    return paths


def write_report(json_path: Path, md_path: Path, plot_dir: Path) -> None:
    """Read ``json_path``; write the Markdown and the plots."""
    results = json.loads(json_path.read_text())
    summary = summarise(results)
    paths = plot_curves(summary, plot_dir)
    rel = {k: Path(os.path.relpath(p, md_path.parent)).as_posix() for k, p in paths.items()}
    md_path.write_text(render_markdown(results, summary, rel))
