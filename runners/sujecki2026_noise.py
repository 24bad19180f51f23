"""Success against ray noise level for quadrotor-study checkpoints, over many fixed layouts.

Every checkpoint runs deterministic attempts in ``specs/sujecki2026/test_unseen.yaml`` with the
ray sensor's ``noise_std`` set to each level, in ``--layouts`` fixed tree layouts
(``layout_seed`` 300, 301, ...; env seed ``SEED + layout index``) of ``--episodes`` attempts
each. A ray's distance element is ``distance / max_length``, so a level of 0.05 is 5 % of the
ray range (1.5 m of 30 m); the noise is added to every element of the ray reading. The interval
is a percentile bootstrap over layouts (attempts in one layout share its trees), seeded.

Usage:
  python runners/sujecki2026_noise.py --checkpoint ppo=reports/sujecki2026/checkpoints/ppo.pt \
      [--checkpoint ppo_noise_dr=PATH] [--layouts 20] [--episodes 25] \
      [--json reports/sujecki2026/noise.json] [--out reports/sujecki2026/noise.md]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from statistics import fmean
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

from uavspec.study.bootstrap import LAYOUT_METHOD, RESAMPLES, layout_interval

UNSEEN = "specs/sujecki2026/test_unseen.yaml"
LEVELS = (0.0, 0.02, 0.05, 0.08, 0.10)
FIRST_LAYOUT = 300  # layout seeds 300.. are used nowhere else in the study
SEED = 4242  # env seed of layout 0 (layout j: SEED + j), not a seed of the study


def evaluate_cell(checkpoint: Path, level: float, layout: int, episodes: int) -> dict[str, Any]:
    """One checkpoint, one noise level, one fixed layout: the evaluation as a dict."""
    from uavspec.algos import load_policy
    from uavspec.envs.factory import make_vec_env
    from uavspec.spec.loader import load_spec
    from uavspec.study.evaluate import evaluate

    overrides = {
        "sensors.0.noise_std": level,
        "scenario.obstacles.layout_seed": FIRST_LAYOUT + layout,
    }
    spec = load_spec(UNSEEN, overrides)
    seed = SEED + layout
    policy = load_policy(checkpoint, seed=seed)
    env = make_vec_env(spec, min(episodes, 100), seed=seed)
    result = evaluate(env, lambda obs: policy.act(obs, deterministic=True), episodes)
    return {
        "layout_seed": FIRST_LAYOUT + layout,
        "env_seed": seed,
        "episodes": result.episodes,
        "successes": result.successes,
        "outcomes": result.outcomes,
    }


def run(
    checkpoints: dict[str, Path], levels: list[float], layouts: int, episodes: int
) -> dict[str, Any]:
    """Every cell of the table, with per-layout counts."""
    rows: list[dict[str, Any]] = []
    for label, path in checkpoints.items():
        for level in levels:
            cells = [evaluate_cell(path, level, j, episodes) for j in range(layouts)]
            rates = [c["successes"] / c["episodes"] for c in cells]
            interval = layout_interval(
                [c["successes"] for c in cells], [c["episodes"] for c in cells]
            )
            low, high = interval if interval is not None else (float("nan"), float("nan"))
            rows.append(
                {
                    "checkpoint": label,
                    "path": str(path),
                    "noise_std": level,
                    "success_rate": fmean(rates),
                    "interval": [low, high],
                    "layouts": cells,
                }
            )
            print(f"{label:>16}  noise {level:.2f}: {fmean(rates):.3f} [{low:.3f}, {high:.3f}]")
    return {
        "spec": UNSEEN,
        "sensor": "sensors.0 (rays); noise_std in units of the ray range",
        "levels": levels,
        "layouts": layouts,
        "episodes_per_layout": episodes,
        "first_layout_seed": FIRST_LAYOUT,
        "first_env_seed": SEED,
        "bootstrap_resamples": RESAMPLES,
        "interval_method": LAYOUT_METHOD,
        "deterministic": True,
        "rows": rows,
    }


def markdown(results: dict[str, Any]) -> str:
    """The table: one row per checkpoint, one column per noise level."""
    levels = results["levels"]
    labels = list(dict.fromkeys(r["checkpoint"] for r in results["rows"]))
    cell = {(r["checkpoint"], r["noise_std"]): r for r in results["rows"]}
    lines = [
        "# Success against ray noise",
        "",
        f"Deterministic attempts in `{results['spec']}` with the ray sensor's `noise_std` at "
        "each level (fraction of the ray range: 0.05 = 5 % = 1.5 m of 30 m), in "
        f"{results['layouts']} fixed layouts (`layout_seed` {results['first_layout_seed']}..) "
        f"x {results['episodes_per_layout']} attempts; success rate averaged over layouts and, "
        f"in brackets, a {results['bootstrap_resamples']}-resample bootstrap 95 % interval over "
        "layouts. Written by `runners/sujecki2026_noise.py`.",
        "",
        "| checkpoint | " + " | ".join(f"noise {v:g}" for v in levels) + " |",
        "| --- | " + " | ".join("---:" for _ in levels) + " |",
    ]
    for label in labels:
        values = []
        for v in levels:
            r = cell[(label, v)]
            lo, hi = r["interval"]
            values.append(f"{r['success_rate']:.2f} [{lo:.2f}, {hi:.2f}]")
        lines.append(f"| {label} | " + " | ".join(values) + " |")
    return "\n".join(lines) + "\n"


def _checkpoint(text: str) -> tuple[str, Path]:
    label, sep, path = text.partition("=")
    if not sep or not label or not path:
        raise argparse.ArgumentTypeError(f"expected LABEL=PATH, got {text!r}")
    return label, Path(path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--checkpoint",
        type=_checkpoint,
        action="append",
        required=True,
        metavar="LABEL=PATH",
        help="a checkpoint to evaluate (repeatable)",
    )
    parser.add_argument("--levels", type=float, nargs="+", default=list(LEVELS))
    parser.add_argument("--layouts", type=int, default=20, help="fixed layouts per cell")
    parser.add_argument("--episodes", type=int, default=25, help="attempts per layout")
    parser.add_argument("--json", default="reports/sujecki2026/noise.json")
    parser.add_argument("--out", default="reports/sujecki2026/noise.md")
    args = parser.parse_args()  # fmt: skip
    if args.layouts < 1 or args.episodes < 1:
        parser.error("--layouts and --episodes must be >= 1")
    checkpoints = dict(args.checkpoint)
    missing = [str(p) for p in checkpoints.values() if not p.is_file()]
    if missing:
        parser.error(f"no checkpoint file {', '.join(missing)}")
    results = run(checkpoints, args.levels, args.layouts, args.episodes)
    for name, text in (
        (args.json, json.dumps(results, indent=2) + "\n"),
        (args.out, markdown(results)),
    ):
        Path(name).parent.mkdir(parents=True, exist_ok=True)
        Path(name).write_text(text, encoding="utf-8")
        print(f"wrote {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
