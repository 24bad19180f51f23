"""The observation ablation of the quadrotor study: run every variant, tabulate what it got.

Each variant in ``specs/sujecki2026/ablation/`` (except the shared protocol) is one
``uavspec run`` into ``RUNS/<variant>/`` (resumed when it is there already); ``--jobs`` of
them run side by side, one CPU core each. The table is read from each run's results.json
and the spec itself, nothing else.

Usage: python runners/sujecki2026_ablation.py [--out reports/sujecki2026/ablation.md]
       [--runs runs/sujecki2026-ablation] [--jobs 2] [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

ABLATION = Path("specs/sujecki2026/ablation")
ORDER = ("full", "fewer_rays", "no_target_rays", "no_internal_state", "no_target_bearing")


def variants() -> list[Path]:
    found = {p.stem: p for p in ABLATION.glob("*.yaml") if p.stem != "protocol"}
    return [found[name] for name in ORDER if name in found] + [
        p for name, p in sorted(found.items()) if name not in ORDER
    ]


def run_variant(spec: Path, runs: Path, quick: bool) -> tuple[Path, float, int]:
    out = runs / spec.stem
    cmd = [sys.executable, "-m", "uavspec.cli", "run", str(spec), "--out", str(out)]
    cmd += ["--no-progress", "--no-report"] + (["--quick"] if quick else [])
    start = time.perf_counter()
    code = subprocess.run(cmd, check=False).returncode
    return out, time.perf_counter() - start, code


def describe(spec: Path) -> dict[str, Any]:
    """The variant's leading comment, observation size and sensors."""
    from uavspec.envs.factory import make_vec_env
    from uavspec.spec.loader import load_spec

    loaded = load_spec(spec)
    env = make_vec_env(loaded, 1, seed=0)
    size = int(env.sim.observation_size)
    env.close()
    comment = []
    for line in spec.read_text().splitlines():
        if not line.startswith("#"):
            break
        comment.append(line[1:].strip())
    sensors = ", ".join(s.kind for s in loaded.sensors)
    return {"observations": size, "what": " ".join(comment), "sensors": sensors}


def row(spec: Path, out: Path, wall: float, code: int) -> list[str]:
    info = describe(spec)
    results_file = out / "results.json"
    if code != 0 or not results_file.is_file():
        return [spec.stem, str(info["observations"]), f"failed (exit {code})", "–", "–", "–"]
    results = json.loads(results_file.read_text())
    ev = results["algorithms"]["ppo"]["evaluation"]
    lo, hi = ev["success_interval"]
    fails = ", ".join(f"{k} {v}" for k, v in ev["outcomes"].items() if k != "success" and v)
    trained = sum(
        t["timing"]["wall_time_s"] or 0.0
        for stage in results["algorithms"]["ppo"]["stages"]
        for t in stage["trials"]
    )
    return [
        f"`{spec.stem}`",
        str(info["observations"]),
        f"{ev['successes']}/{ev['episodes']}",
        f"[{lo:.2f}, {hi:.2f}]",
        fails or "none",
        f"{trained / 60:.1f}",
    ]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="reports/sujecki2026/ablation.md")
    parser.add_argument("--runs", default="runs/sujecki2026-ablation")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="budgets / 10 (a smoke run)")
    args = parser.parse_args()
    specs = variants()
    runs = Path(args.runs)
    started = time.perf_counter()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        done = list(pool.map(lambda s: run_variant(s, runs, args.quick), specs))
    total = time.perf_counter() - started
    header = ["variant", "observations", "successes (unseen)", "Wilson 95 %", "failures",
              "training min †"]  # fmt: skip
    lines = [
        "# Observation ablation (quadrotor study)",
        "",
        "PPO through the three stages with the fixed hyperparameters of the study's `ppo` "
        "entry (one trial per stage, no search), trees stage 1.5M steps; 100 deterministic "
        "attempts in the unseen scenario, seen through the variant's own sensors. One training "
        "seed per variant: differences of about 10 points are within the run-to-run spread. "
        f"Written by `runners/sujecki2026_ablation.py`{' --quick' if args.quick else ''} "
        f"({len(specs)} variants, {args.jobs} at a time; this invocation took {total / 60:.1f} "
        "min †, less when it resumed finished runs).",
        "",
        "| " + " | ".join(header) + " |",
        "| --- | ---: | ---: | --- | --- | ---: |",
    ]
    lines += [
        "| " + " | ".join(row(spec, *result)) + " |"
        for spec, result in zip(specs, done, strict=True)
    ]
    lines += ["", "Variants:", ""]
    lines += [f"- `{spec.stem}`: {describe(spec)['what']}" for spec in specs]
    lines += ["", "† wall-clock time, differs between identical runs."]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0 if all(code == 0 for _, _, code in done) else 1


if __name__ == "__main__":
    sys.exit(main())
