"""The observation ablation of the quadrotor study: run every variant, tabulate what it got.

Each variant in ``specs/sujecki2026/ablation/`` (except the shared protocol) is one
``uavspec run`` into ``RUNS/<variant>/`` (resumed when it is there already); ``--jobs`` of
them run side by side, one CPU core each. Each run's results.json is copied (without
trajectories) to ``reports/sujecki2026/ablation/<variant>.json``, and the table is read from
those copies and the specs, nothing else: ``--render-only`` rebuilds it from the committed
copies without training.

Usage: python runners/sujecki2026_ablation.py [--out reports/sujecki2026/ablation.md]
       [--runs runs/sujecki2026-ablation] [--jobs 2] [--quick] [--render-only]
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


def strip_trajectories(value: Any) -> Any:
    """``value`` (a results.json tree) without the kept episode paths and their obstacles."""
    if isinstance(value, dict):
        return {
            k: strip_trajectories(v)
            for k, v in value.items()
            if k not in ("trajectories", "obstacles")
        }
    if isinstance(value, list):
        return [strip_trajectories(v) for v in value]
    return value


def collect(spec: Path, out: Path, code: int, evidence: Path) -> None:
    """Copy the variant's results.json (without trajectories) into the committed evidence."""
    results_file = out / "results.json"
    target = evidence / f"{spec.stem}.json"
    if code != 0 or not results_file.is_file():
        target.unlink(missing_ok=True)
        return
    results = strip_trajectories(json.loads(results_file.read_text()))
    evidence.mkdir(parents=True, exist_ok=True)
    target.write_text(json.dumps(results, indent=1) + "\n", encoding="utf-8")


def _cell(evaluation: dict[str, Any]) -> str:
    interval = evaluation.get("success_interval")
    where = f" [{interval[0]:.2f}, {interval[1]:.2f}]" if interval else ""
    return f"{evaluation['successes']}/{evaluation['episodes']}{where}"


def row(spec: Path, evidence: Path) -> list[str]:
    info = describe(spec)
    results_file = evidence / f"{spec.stem}.json"
    if not results_file.is_file():
        return [spec.stem, str(info["observations"]), "not run (or failed)", "–", "–", "–"]
    results = json.loads(results_file.read_text())
    algo = results["algorithms"]["ppo"]
    ev = algo["evaluation"]
    mirrored = (algo.get("scenarios") or {}).get("mirrored", {}).get("evaluation")
    fails = ", ".join(f"{k} {v}" for k, v in ev["outcomes"].items() if k != "success" and v)
    trained = sum(
        t["timing"]["wall_time_s"] or 0.0
        for stage in results["algorithms"]["ppo"]["stages"]
        for t in stage["trials"]
    )
    return [
        f"`{spec.stem}`",
        str(info["observations"]),
        _cell(ev),
        _cell(mirrored) if mirrored else "–",
        fails or "none",
        f"{trained / 60:.1f}",
    ]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="reports/sujecki2026/ablation.md")
    parser.add_argument("--runs", default="runs/sujecki2026-ablation")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="budgets / 10 (a smoke run)")
    parser.add_argument(
        "--evidence", default="reports/sujecki2026/ablation", help="folder of the results copies"
    )
    parser.add_argument(
        "--render-only", action="store_true", help="rebuild the table from the copies only"
    )
    args = parser.parse_args()
    specs = variants()
    runs, evidence = Path(args.runs), Path(args.evidence)
    codes = [0] * len(specs)
    if not args.render_only:
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            done = list(pool.map(lambda s: run_variant(s, runs, args.quick), specs))
        for spec, (out, _, code) in zip(specs, done, strict=True):
            collect(spec, out, code, evidence)
        codes = [code for _, _, code in done]
    header = ["variant", "observations", "in_distribution (layout bootstrap 95 %)",
              "mirrored (development set)", "failures (in_distribution)",
              "training min †"]  # fmt: skip
    lines = [
        "# Observation ablation (quadrotor study)",
        "",
        "PPO through the three stages with the fixed hyperparameters of the study's `ppo` "
        "entry (one trial per stage, no search), trees stage 1.5M steps; deterministic attempts "
        "in the final suite's `in_distribution` cell (20 fixed layouts x 25 starts) and the "
        "development set's `mirrored` cell, seen through the variant's own sensors. One "
        "training seed per variant: differences of about 10 points are within the run-to-run "
        f"spread. Written by `runners/sujecki2026_ablation.py`{' --quick' if args.quick else ''}"
        f" from the results copies in `{evidence.as_posix()}/`.",
        "",
        "| " + " | ".join(header) + " |",
        "| --- | ---: | ---: | --- | --- | ---: |",
    ]
    lines += ["| " + " | ".join(row(spec, evidence)) + " |" for spec in specs]
    lines += ["", "Variants:", ""]
    lines += [f"- `{spec.stem}`: {describe(spec)['what']}" for spec in specs]
    lines += ["", "† wall-clock time, differs between identical runs."]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0 if all(code == 0 for code in codes) else 1


if __name__ == "__main__":
    sys.exit(main())
