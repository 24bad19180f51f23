"""The attacker/defender study of Chen et al. (2024), end to end: train, collect, render.

1. **Train.** ``uavspec run`` of ``specs/chen2024/original.yaml`` and ``redesigned.yaml`` for each
   seed (``--set seed=S``), and of ``ablation_elapsed_time.yaml`` for the first, ``--jobs`` runs
   at a time, each in ``RUNS/VARIANT/seed-S`` (a killed
   study resumes: a finished run is read back, an unfinished one goes on).
2. **Collect** into ``OUT`` (``reports/chen2024``) the files every number of the report is read
   from: ``results/VARIANT-seedS.json`` (the run's results.json: its final test of 500 games per
   scenario), ``games/VARIANT-seedS.jsonl`` (every training game: outcome, winner, length and
   each drone's return), ``checkpoints/VARIANT-seedS.pt`` (both drones' policies), and
   ``trajectories.json``: a few test games of each seed-0 checkpoint replayed with their paths.
3. **Render** ``OUT/README.md`` and ``OUT/plots/`` with ``runners/chen2024_report.py``.

Usage: python runners/chen2024.py [--seeds 0 1 2] [--jobs 2] [--runs runs/chen2024]
       [--out reports/chen2024] [--collect-only]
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _study_runs import one_slot, run_spec

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs" / "chen2024"
VARIANTS = ("original", "redesigned")
ABLATIONS = ("ablation_elapsed_time",)  # trained with the first seed only
TRAJECTORY_GAMES = 4  # per scenario, from the seed-0 checkpoint of each variant
STAGE, ALGORITHM = "main", "sac_vs_sac"


def run_dir(runs: Path, variant: str, seed: int) -> Path:
    return runs / variant / f"seed-{seed}"


def train_one(runs: Path, variant: str, seed: int) -> tuple[str, int, float, int]:
    """One ``uavspec run`` (resumed if its folder exists); (variant, seed, wall s, exit code)."""
    wall, code = run_spec(SPECS / f"{variant}.yaml", seed, run_dir(runs, variant, seed))
    return variant, seed, wall, code


def train_all(runs: Path, seeds: list[int], jobs: int) -> dict[str, float]:
    """Every (variant, seed) run, ``jobs`` at a time; their wall times [s] by ``VARIANT-seedS``."""
    chains = [(v, s) for s in seeds for v in VARIANTS] + [(a, seeds[0]) for a in ABLATIONS]
    walls: dict[str, float] = {}
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for variant, seed, wall, code in pool.map(lambda c: train_one(runs, *c), chains):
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


def collect(runs: Path, out: Path, seeds: list[int], walls: dict[str, float]) -> None:
    for sub in ("results", "games", "checkpoints"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    runs_done = [(v, s) for v in VARIANTS for s in seeds] + [(a, seeds[0]) for a in ABLATIONS]
    for variant, seed in runs_done:
        name, slot = f"{variant}-seed{seed}", _slot(runs, variant, seed)
        results = json.loads((run_dir(runs, variant, seed) / "results.json").read_text())
        _write(out / "results" / f"{name}.json", results)
        shutil.copyfile(slot / "games.jsonl", out / "games" / f"{name}.jsonl")
        shutil.copyfile(slot / "checkpoint.pt", out / "checkpoints" / f"{name}.pt")
    timing = {"runs": walls, "seeds": seeds} if walls else None
    if timing is not None:
        _write(out / "timing.json", timing)
    _write(out / "trajectories.json", trajectories(out, seeds[0]))


def _write(path: Path, value: Any) -> None:
    path.write_text(json.dumps(value, indent=1, sort_keys=True) + "\n", encoding="utf-8")


def trajectories(out: Path, seed: int) -> dict[str, Any]:
    """A few test games (sampled actions, the final test's seed) of each variant's seed-``seed``
    checkpoint with every drone's path: variant -> scenario -> list of games."""
    from uavspec.study.runner import load_plan
    from uavspec.study.scenario_cells import evaluation_seed

    found: dict[str, Any] = {}
    for variant in VARIANTS:
        checkpoint = out / "checkpoints" / f"{variant}-seed{seed}.pt"
        plan = load_plan(SPECS / f"{variant}.yaml")
        test_seed = int(evaluation_seed(plan)) + seed  # the final test's (spec seed 0 + S + 1)
        found[variant] = {
            scenario.name: _play(checkpoint, scenario.spec, seed=test_seed)
            for scenario in plan.scenarios
        }
    return found


def _play(checkpoint: Path, spec: Any, *, seed: int) -> list[dict[str, Any]]:
    """``TRAJECTORY_GAMES`` games of the checkpoint's drones (sampled actions) on ``spec``,
    with each drone's position after every decision."""
    from uavspec.study.game_paths import play_game_paths

    return play_game_paths(checkpoint, spec, TRAJECTORY_GAMES, seed=seed, deterministic=False)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--runs", type=Path, default=ROOT / "runs" / "chen2024")
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "chen2024")
    p.add_argument("--collect-only", action="store_true", help="skip training (runs exist)")
    args = p.parse_args()
    start = time.perf_counter()
    walls = {} if args.collect_only else train_all(args.runs, args.seeds, args.jobs)
    collect(args.runs, args.out, args.seeds, walls)
    if walls:
        timing = json.loads((args.out / "timing.json").read_text())
        timing["study_wall_s"] = time.perf_counter() - start
        timing["jobs"] = args.jobs
        _write(args.out / "timing.json", timing)
    subprocess.check_call([sys.executable, str(ROOT / "runners" / "chen2024_report.py"),
                           "--out", str(args.out)])  # fmt: skip


if __name__ == "__main__":
    main()
