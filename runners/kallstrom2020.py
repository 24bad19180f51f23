"""The reconnaissance study of Källström & Heintz (2020), end to end: train, collect, render.

1. **Train.** ``uavspec run`` of each variant ``specs/kallstrom2020/recon_VARIANT.yaml``
   (Fix5, Fix10, Fix20: a fixed area radius; Cur1-3: the radius drawn per episode from the
   intervals of Table I) for each seed (``--set seed=S``), ``--jobs`` runs at a time, each in
   ``RUNS/VARIANT/seed-S`` (a killed study resumes: a finished run is read back, an unfinished
   one goes on).
2. **Collect** into ``OUT`` (``reports/kallstrom2020``) the files every number of the report
   is read from: ``results/VARIANT-seedS.json`` (the run's results.json: its final test at
   R = 5, 10 and 20 km, every test game's return summed over both aircraft),
   ``curves/VARIANT-seedS.json`` (the training games in windows of ``WINDOW``: mean summed
   return, share searched, the radii drawn), ``checkpoints/VARIANT-seedS.pt`` (the trained
   actor and critics) and ``trajectories.json`` (a few test games of the seed-0 checkpoints
   replayed with their paths).
3. **Render** ``OUT/README.md`` and ``OUT/plots/`` with ``runners/kallstrom2020_report.py``.

Usage: python runners/kallstrom2020.py [--seeds 0 1 2 3 4] [--jobs 2]
       [--variants fix5 ...] [--runs runs/kallstrom2020] [--out reports/kallstrom2020]
       [--collect-only] [--quick]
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

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs" / "kallstrom2020"
VARIANTS = ("fix5", "fix10", "fix20", "cur1", "cur2", "cur3")
STAGE, ALGORITHM = "main", "maddpg"
WINDOW = 50  # training games per point of the learning curves
TRAJECTORY_GAMES = 3  # per test radius, from the seed-0 checkpoint of each variant


def run_dir(runs: Path, variant: str, seed: int) -> Path:
    return runs / variant / f"seed-{seed}"


def train_one(
    runs: Path, variant: str, seed: int, quick: bool = False
) -> tuple[str, int, float, int]:
    """One ``uavspec run`` (resumed if its folder exists; ``quick``: its smoke-run budget);
    (variant, seed, wall s, exit code)."""
    spec = SPECS / f"recon_{variant}.yaml"
    wall, code = run_spec(spec, seed, run_dir(runs, variant, seed), quick=quick)
    return variant, seed, wall, code


def train_all(
    runs: Path, variants: list[str], seeds: list[int], jobs: int, quick: bool = False
) -> dict[str, float]:
    """Every (variant, seed) run, ``jobs`` at a time, the slowest variants (the largest areas,
    the longest episodes) first; their wall times [s] by ``VARIANT-seedS``."""
    order = sorted(variants, key=lambda v: v in ("fix5", "fix10"))
    chains = [(v, s) for s in seeds for v in order]
    walls: dict[str, float] = {}
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for variant, seed, wall, code in pool.map(
            lambda c: train_one(runs, *c, quick=quick), chains
        ):
            name = f"{variant}-seed{seed}"
            if code != 0:
                log = run_dir(runs, variant, seed).parent / f"seed-{seed}.log"
                sys.exit(f"{name} failed (exit {code}); see {log}")
            walls[name] = wall
            print(f"{name}: {wall / 60:.1f} min", flush=True)
    return walls


def _slot(runs: Path, variant: str, seed: int) -> Path:
    """The run's one trial folder (one stage, one trial)."""
    return one_slot(run_dir(runs, variant, seed), STAGE, ALGORITHM)


def curve(games_file: Path) -> dict[str, Any]:
    """The training games of a run in windows of ``WINDOW`` games (in the order they ended):
    the games and env steps done at each window's end, the mean return summed over the
    aircraft, the share of games where every point was visited, and the mean length."""
    games = [json.loads(line) for line in games_file.read_text().splitlines() if line]
    steps = np.cumsum([g["length"] for g in games])
    points: dict[str, list[float]] = {k: [] for k in ("games", "steps", "return", "searched",
                                                        "length")}  # fmt: skip
    for end in range(WINDOW, len(games) + 1, WINDOW):
        window = games[end - WINDOW : end]
        points["games"].append(end)
        points["steps"].append(int(steps[end - 1]) * 1.0)
        points["return"].append(
            round(float(np.mean([sum(g["returns"].values()) for g in window])), 3)
        )
        points["searched"].append(float(np.mean([g["outcome"] == "searched" for g in window])))
        points["length"].append(round(float(np.mean([g["length"] for g in window])), 2))
    return {"window": WINDOW, "total_games": len(games), **points}


def collect(
    runs: Path, out: Path, variants: list[str], seeds: list[int], walls: dict[str, float]
) -> None:
    for sub in ("results", "curves", "checkpoints"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    for variant in variants:
        for seed in seeds:
            name, slot = f"{variant}-seed{seed}", _slot(runs, variant, seed)
            results = json.loads((run_dir(runs, variant, seed) / "results.json").read_text())
            write_json(out / "results" / f"{name}.json", results)
            write_json(out / "curves" / f"{name}.json", curve(slot / "games.jsonl"))
            shutil.copyfile(slot / "checkpoint.pt", out / "checkpoints" / f"{name}.pt")
    if walls:
        previous = out / "timing.json"
        timing = json.loads(previous.read_text()) if previous.exists() else {"runs": {}}
        timing["runs"].update(walls)
        timing["seeds"] = seeds
        write_json(previous, timing)
    write_json(out / "trajectories.json", trajectories(out, variants, seeds[0]))


def write_json(path: Path, value: Any) -> None:
    path.write_text(json.dumps(value, indent=1, sort_keys=True) + "\n", encoding="utf-8")


def trajectories(out: Path, variants: list[str], seed: int) -> dict[str, Any]:
    """A few test games (deterministic actions, the final test's seed) of each variant's
    seed-``seed`` checkpoint with both aircraft's paths and the points of interest:
    variant -> scenario -> list of games (:func:`play_games`)."""
    from uavspec.study.runner import load_plan
    from uavspec.study.scenario_cells import evaluation_seed

    found: dict[str, Any] = {}
    for variant in variants:
        checkpoint = out / "checkpoints" / f"{variant}-seed{seed}.pt"
        plan = load_plan(SPECS / f"recon_{variant}.yaml")
        test_seed = int(evaluation_seed(plan)) + seed
        found[variant] = {
            scenario.name: play_games(checkpoint, scenario.spec, TRAJECTORY_GAMES, seed=test_seed)
            for scenario in plan.scenarios
        }
    return found


def play_games(checkpoint: Path, spec: Any, n: int, *, seed: int) -> list[dict[str, Any]]:
    """``n`` test games of a game checkpoint (deterministic actions) with every aircraft's
    (x, y) path and the points of interest (:func:`uavspec.study.game_paths.play_game_paths`)."""
    from uavspec.study.game_paths import play_game_paths

    return play_game_paths(checkpoint, spec, n, seed=seed, dims=2, decimals=1)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--runs", type=Path, default=ROOT / "runs" / "kallstrom2020")
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "kallstrom2020")
    p.add_argument("--collect-only", action="store_true", help="skip training (runs exist)")
    p.add_argument("--quick", action="store_true", help="smoke-run budgets (checks the chain)")
    args = p.parse_args()
    start = time.perf_counter()
    walls = (
        {}
        if args.collect_only
        else train_all(args.runs, args.variants, args.seeds, args.jobs, args.quick)
    )
    collect(args.runs, args.out, args.variants, args.seeds, walls)
    if walls:
        timing = json.loads((args.out / "timing.json").read_text())
        timing["study_wall_s"] = time.perf_counter() - start
        timing["jobs"] = args.jobs
        write_json(args.out / "timing.json", timing)
    subprocess.check_call([sys.executable, str(ROOT / "runners" / "kallstrom2020_report.py"),
                           "--out", str(args.out)])  # fmt: skip


if __name__ == "__main__":
    main()
