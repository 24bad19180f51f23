"""The airstrike study of Källström & Heintz (2020), end to end: train, collect, render.

1. **Train.** ``uavspec run specs/kallstrom2020/airstrike.yaml --set seed=S`` for each seed,
   ``--jobs`` runs at a time, each in ``RUNS/airstrike/seed-S``; every run trains MADDPG and
   independent DDPG (the spec's two algorithms) and tests both at theta = 0.2, 0.5 and 0.8.
   A killed study resumes (a finished run is read back, an unfinished one goes on).
2. **Collect** into ``OUT`` (``reports/kallstrom2020/airstrike``): ``results/seedS.json`` (the
   run's results.json: each objective's sum per test game, mean and std, per aircraft),
   ``curves/ALGO-seedS.json`` (the training games in windows: return and each objective),
   ``checkpoints/ALGO-seedS.pt`` and ``trajectories.json`` (test games of the seed-0
   checkpoints at theta = 0.2 and 0.8, with their paths).
3. **Render** ``OUT/README.md`` and ``OUT/plots/`` with ``runners/kallstrom2020_report.py
   --airstrike``.

Usage: python runners/kallstrom2020_airstrike.py [--seeds 0 1 2 3 4] [--jobs 2]
       [--runs runs/kallstrom2020] [--out reports/kallstrom2020/airstrike] [--collect-only]
       [--quick]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _study_runs import one_slot, run_spec
from kallstrom2020 import play_games, write_json

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "kallstrom2020" / "airstrike.yaml"
ALGORITHMS = ("maddpg", "ddpg")
STAGE = "main"
WINDOW = 100  # training games per point of the learning curves
TRAJECTORY_GAMES = 3  # per theta shown, from each algorithm's seed-0 checkpoint
SHOWN_THETAS = ("theta02", "theta08")


def train_one(runs: Path, seed: int, quick: bool) -> tuple[int, float, int]:
    wall, code = run_spec(SPEC, seed, runs / "airstrike" / f"seed-{seed}", quick=quick)
    return seed, wall, code


def train_all(runs: Path, seeds: list[int], jobs: int, quick: bool) -> dict[str, float]:
    walls: dict[str, float] = {}
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for seed, wall, code in pool.map(lambda s: train_one(runs, s, quick), seeds):
            if code != 0:
                sys.exit(f"seed {seed} failed (exit {code}); see {runs}/airstrike/seed-{seed}.log")
            walls[f"seed{seed}"] = wall
            print(f"airstrike seed {seed}: {wall / 60:.1f} min", flush=True)
    return walls


def curve(games_file: Path, agent: str = "strike") -> dict[str, Any]:
    """The training games in windows of ``WINDOW``: games and env steps at each window's end,
    the strike aircraft's mean return (the reward is shared: the escort's is the same) and
    each reward term's mean sum per game."""
    games = [json.loads(line) for line in games_file.read_text().splitlines() if line]
    steps = np.cumsum([g["length"] for g in games])
    terms = sorted(games[0]["terms"][agent]) if games else []
    points: dict[str, Any] = {"games": [], "steps": [], "return": [], "length": []}
    points["terms"] = {t: [] for t in terms}
    for end in range(WINDOW, len(games) + 1, WINDOW):
        window = games[end - WINDOW : end]
        points["games"].append(end)
        points["steps"].append(int(steps[end - 1]))
        points["return"].append(round(float(np.mean([g["returns"][agent] for g in window])), 3))
        points["length"].append(round(float(np.mean([g["length"] for g in window])), 2))
        for t in terms:
            points["terms"][t].append(
                round(float(np.mean([g["terms"][agent][t] for g in window])), 3)
            )
    return {"window": WINDOW, "total_games": len(games), **points}


def collect(runs: Path, out: Path, seeds: list[int], walls: dict[str, float]) -> None:
    for sub in ("results", "curves", "checkpoints"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    for seed in seeds:
        run = runs / "airstrike" / f"seed-{seed}"
        write_json(
            out / "results" / f"seed{seed}.json", json.loads((run / "results.json").read_text())
        )
        for algorithm in ALGORITHMS:
            slot = one_slot(run, STAGE, algorithm)
            write_json(out / "curves" / f"{algorithm}-seed{seed}.json", curve(slot / "games.jsonl"))
            shutil.copyfile(
                slot / "checkpoint.pt", out / "checkpoints" / f"{algorithm}-seed{seed}.pt"
            )
    if walls:
        write_json(out / "timing.json", {"runs": walls, "seeds": seeds})
    write_json(out / "trajectories.json", trajectories(out, seeds[0]))


def trajectories(out: Path, seed: int) -> dict[str, Any]:
    """Test games of each algorithm's seed-``seed`` checkpoint at the thetas shown, with both
    aircraft's paths: algorithm -> scenario -> list of games."""
    from uavspec.study.runner import load_plan
    from uavspec.study.scenario_cells import evaluation_seed

    plan = load_plan(SPEC)
    test_seed = int(evaluation_seed(plan)) + seed
    scenarios = {s.name: s.spec for s in plan.scenarios if s.name in SHOWN_THETAS}
    return {
        algorithm: {
            name: play_games(
                out / "checkpoints" / f"{algorithm}-seed{seed}.pt",
                spec,
                TRAJECTORY_GAMES,
                seed=test_seed,
            )
            for name, spec in scenarios.items()
        }
        for algorithm in ALGORITHMS
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--runs", type=Path, default=ROOT / "runs" / "kallstrom2020")
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "kallstrom2020" / "airstrike")
    p.add_argument("--collect-only", action="store_true", help="skip training (runs exist)")
    p.add_argument("--quick", action="store_true", help="smoke-run budgets (checks the chain)")
    args = p.parse_args()
    start = time.perf_counter()
    walls = {} if args.collect_only else train_all(args.runs, args.seeds, args.jobs, args.quick)
    collect(args.runs, args.out, args.seeds, walls)
    if walls:
        timing = json.loads((args.out / "timing.json").read_text())
        timing.update(study_wall_s=time.perf_counter() - start, jobs=args.jobs)
        write_json(args.out / "timing.json", timing)
    subprocess.check_call([sys.executable, str(ROOT / "runners" / "kallstrom2020_report.py"),
                           "--airstrike", "--out", str(args.out)])  # fmt: skip


if __name__ == "__main__":
    main()
