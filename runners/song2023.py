"""The air-sea self-play study of Song et al. (2023), end to end: train, collect, render.

1. **Train.** ``uavspec run`` of each variant ``specs/song2023/VARIANT.yaml`` for each seed
   (``--set seed=S``), ``--jobs`` runs at a time, each in ``RUNS/VARIANT/seed-S`` (a killed
   study resumes: a finished run is read back, an unfinished one goes on after its last round).
   The main variant (``pbdb``) of a seed runs first; its cloning stage is then copied into the
   seed's other cloned variants, whose ``pretrain`` section, game, network and seed are the
   same (checked), so the stage that would be recomputed identically is computed once.
2. **Collect** into ``OUT`` (``reports/song2023``) the files every number of the report is
   read from: ``results/VARIANT-seedS.json`` (the run's results.json, its per-game panel test
   and tests against each rule, its learning curve against the rules), ``archives/`` (each
   run's archive and, for the main variant, its pool history), ``rules.json`` (the two rule
   algorithms against the panel: Table 2's first columns), ``league.json`` (a round robin of
   every variant's seed-0 policy, the cloned policy and the two rules), ``checkpoints/``
   (the main variant's final policies and the seed-0 clone) and ``timing.json``.
3. **Render** ``OUT/README.md`` and ``OUT/plots/`` with ``runners/song2023_report.py``.

``--regime`` trains the clip vs clip2 pair at large updates (``pbdb_hot``, ``pbdb_clip_hot``)
instead, outside the study's budget, and collects only their results (``make song2023-regime``).

Usage: python runners/song2023.py [--seeds 0 1 2] [--jobs 2] [--variants pbdb ...]
       [--runs runs/song2023] [--out reports/song2023] [--collect-only] [--quick] [--regime]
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
from _study_runs import run_spec

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs" / "song2023"
MAIN = "pbdb"
VARIANTS = (
    MAIN,
    "pbdb_clip",
    "pb2n",
    "db2n",
    "latest",
    "uniform",
    "window",
    "scripted",
    "pbdb_scratch",
)
REGIME = ("pbdb_hot", "pbdb_clip_hot")
"""clip vs clip2 at large updates (``--regime``): run apart from the study and its budget."""
RULES = ("air_to_air_cooperative", "joint_air_defence")
RULE_PANEL_GAMES = 1000  # each rule against the panel (Table 2's first two columns)
LEAGUE_GAMES = 16  # per ordered pairing (12 entrants: 132 pairings)


def run_dir(runs: Path, variant: str, seed: int) -> Path:
    return runs / variant / f"seed-{seed}"


def study_of(variant: str, seed: int) -> Any:
    from uavspec.selfplay.spec import load_fleet_study

    return load_fleet_study(SPECS / f"{variant}.yaml", {"seed": seed})


def share_pretrain(runs: Path, variant: str, seed: int) -> None:
    """Copy the main variant's finished cloning stage into ``variant``'s run of ``seed`` when
    the two would compute the same one."""
    source = run_dir(runs, MAIN, seed) / "pretrain"
    target = run_dir(runs, variant, seed) / "pretrain"
    if variant == MAIN or target.exists() or not (source / "report.json").is_file():
        return
    main, other = study_of(MAIN, seed), study_of(variant, seed)
    if other.pretrain is None:
        return
    same = (main.pretrain, main.game, main.ppo.net, main.ppo.torch_threads) == (
        other.pretrain, other.game, other.ppo.net, other.ppo.torch_threads,
    )  # fmt: skip
    if same:
        shutil.copytree(source, target)


def train_one(runs: Path, variant: str, seed: int, quick: bool) -> tuple[str, int, float, int]:
    share_pretrain(runs, variant, seed)
    wall, code = run_spec(
        SPECS / f"{variant}.yaml", seed, run_dir(runs, variant, seed), quick=quick
    )
    return variant, seed, wall, code


def train(
    runs: Path, variants: list[str], seeds: list[int], jobs: int, quick: bool
) -> dict[str, Any]:
    started = time.perf_counter()
    walls: dict[str, float] = {}
    order = [(v, s) for s in seeds for v in variants if v == MAIN]
    order += [(v, s) for s in seeds for v in variants if v != MAIN]
    failed = []
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        # the main variant's runs first: the others wait for their seed's cloning stage
        mains = [pool.submit(train_one, runs, v, s, quick) for v, s in order if v == MAIN]
        results = [f.result() for f in mains]
        others = [pool.submit(train_one, runs, v, s, quick) for v, s in order if v != MAIN]
        results += [f.result() for f in others]
    for variant, seed, wall, code in results:
        walls[f"{variant}-seed{seed}"] = wall
        print(f"{variant} seed {seed}: {wall / 60:.1f} min, exit {code}", flush=True)
        if code != 0:
            failed.append(f"{variant} seed {seed}")
    if failed:
        raise SystemExit(f"runs failed: {', '.join(failed)} (see their seed-S.log)")
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
    )
    return {
        "wall_s": time.perf_counter() - started,
        "jobs": jobs,
        "commit": commit.stdout.strip() or None,
        "runs_s": walls,
    }


def _read_lines(path: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


def collect(
    runs: Path, out: Path, variants: list[str], seeds: list[int], timing: dict[str, Any] | None
) -> None:
    collect_results(runs, out, variants, seeds)
    first = seeds[0]
    if (run_dir(runs, MAIN, first) / "pretrain" / "policy.pt").is_file():
        shutil.copy(
            run_dir(runs, MAIN, first) / "pretrain" / "policy.pt",
            out / "checkpoints" / f"pretrained-seed{first}.pt",
        )
    if timing is not None:
        (out / "timing.json").write_text(json.dumps(timing, indent=2) + "\n", encoding="utf-8")


def collect_results(runs: Path, out: Path, variants: list[str], seeds: list[int]) -> None:
    """Each run's results, tests, curve and archive (and the main variant's pool history and
    final policy) into ``out``."""
    for folder in ("results", "archives", "checkpoints"):
        (out / folder).mkdir(parents=True, exist_ok=True)
    for variant in variants:
        for seed in seeds:
            run = run_dir(runs, variant, seed)
            record = json.loads((run / "results.json").read_text(encoding="utf-8"))
            record["test_games_per_game"] = json.loads(
                (run / "test.json").read_text(encoding="utf-8")
            )
            curve = run / "self_play" / "curve.jsonl"
            record["curve"] = _read_lines(curve) if curve.is_file() else []
            name = f"{variant}-seed{seed}"
            (out / "results" / f"{name}.json").write_text(
                json.dumps(record) + "\n", encoding="utf-8"
            )
            shutil.copy(
                run / "self_play" / "archive.json", out / "archives" / f"{name}-archive.json"
            )
            if variant == MAIN:
                shutil.copy(
                    run / "self_play" / "pool_history.json",
                    out / "archives" / f"{name}-pool_history.json",
                )
                shutil.copy(run / "self_play" / "final.pt", out / "checkpoints" / f"{name}.pt")


def rules_against_panel(out: Path, games: int) -> None:
    from uavspec.selfplay.evaluate import panel_names, play_test_games
    from uavspec.selfplay.policy_io import derived_seed

    study = study_of(MAIN, 0)
    record = {}
    for rule in RULES:
        played = play_test_games(
            study, rule, panel_names(study), games, derived_seed(study.seed, 41)
        )
        record[rule] = {
            "opponents": played.opponents,
            **{k: v.tolist() for k, v in played.per_game().items()},
        }
    (out / "rules.json").write_text(json.dumps(record) + "\n", encoding="utf-8")


def league(runs: Path, out: Path, variants: list[str], seed: int, games: int) -> None:
    from uavspec.selfplay.league import run_fleet_league

    entrants = [str(run_dir(runs, v, seed) / "self_play" / "final.pt") for v in variants]
    entrants.append(str(run_dir(runs, MAIN, seed) / "pretrain" / "policy.pt"))
    entrants += [f"script:{rule}" for rule in RULES]
    record = run_fleet_league(
        study_of(MAIN, seed), entrants, games=games, seed=2023, deterministic=False, resamples=1000
    )
    names = [*variants, "pretrained", *RULES]
    record["names"] = dict(zip(entrants, names, strict=True))
    record = _under(record, runs)
    (out / "league.json").write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")


def _under(value: Any, runs: Path) -> Any:
    """``value`` (a JSON record) with every checkpoint path written relative to ``runs``, so
    that a committed record names no folder of the machine it ran on."""
    prefix = f"{runs}/"
    if isinstance(value, str):
        return value.removeprefix(prefix)
    if isinstance(value, list):
        return [_under(v, runs) for v in value]
    if isinstance(value, dict):
        return {_under(k, runs): _under(v, runs) for k, v in value.items()}
    return value


def main() -> int:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    p.add_argument(
        "--regime",
        action="store_true",
        help="train and collect only the clip vs clip2 pair at large updates "
        f"({', '.join(REGIME)}): their results and timing-regime.json; the study's other "
        "files are left as they are",
    )
    p.add_argument("--runs", type=Path, default=ROOT / "runs" / "song2023")
    p.add_argument("--out", type=Path, default=ROOT / "reports" / "song2023")
    p.add_argument("--collect-only", action="store_true")
    p.add_argument("--quick", action="store_true", help="every run with --quick (a smoke test)")
    args = p.parse_args()
    if args.regime:
        if not args.collect_only:
            regime = train(args.runs, list(REGIME), args.seeds, args.jobs, args.quick)
            path = args.out / "timing-regime.json"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(regime, indent=2) + "\n", encoding="utf-8")
        collect_results(args.runs, args.out, list(REGIME), args.seeds)
        return _render(args.out)
    timing: dict[str, Any] | None = None
    if not args.collect_only:
        timing = train(args.runs, args.variants, args.seeds, args.jobs, args.quick)
        print(f"trained in {timing['wall_s'] / 60:.1f} min with {args.jobs} jobs", flush=True)
    started = time.perf_counter()
    collect(args.runs, args.out, args.variants, args.seeds, timing)
    rules_against_panel(args.out, 100 if args.quick else RULE_PANEL_GAMES)
    league(args.runs, args.out, args.variants, args.seeds[0], 4 if args.quick else LEAGUE_GAMES)
    print(f"collected in {(time.perf_counter() - started) / 60:.1f} min", flush=True)
    if timing is not None:
        timing["collect_s"] = time.perf_counter() - started
        (args.out / "timing.json").write_text(json.dumps(timing, indent=2) + "\n", encoding="utf-8")
    return _render(args.out)


def _render(out: Path) -> int:
    report = ROOT / "runners" / "song2023_report.py"
    return subprocess.call([sys.executable, str(report), "--out", str(out)])


if __name__ == "__main__":
    raise SystemExit(main())
