"""Wall time of a fleet self-play study's first rounds, this checkout beside another's.

Each checkout runs, in its own process one after the other, the study's cloning stage and its
first ``--rounds`` self-play rounds (:func:`~uavspec.selfplay.pretrain.run_pretrain`, then
:class:`~uavspec.selfplay.loop.SelfPlayRun`: the initial archive's gauge and learning-curve
point, then the rounds) in ``OUT/<name>``, with the same seed; ``--repeat`` times, alternating
(the cloning stage is reused after the first). Printed: each stage's and each round's wall and
CPU seconds, medians, side by side. Then the files both wrote are compared: ``rounds.jsonl``,
``curve.jsonl``, ``archive.json``, ``pool_history.json`` and the cloning report must be the
same bytes (no timing in them: times go to ``perf.jsonl``), and the final policies' tensors
equal. Exits 1 on a difference.

Usage::

    python runners/bench_selfplay.py --reference ../uavspec-main [--spec specs/song2023/pbdb.yaml]
        [--rounds 2] [--seed 0] [--repeat 1] [--out runs/bench_selfplay]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SAME_BYTES = (
    "pretrain/report.json",
    "self_play/rounds.jsonl",
    "self_play/curve.jsonl",
    "self_play/archive.json",
    "self_play/pool_history.json",
)


def run(spec: Path, rounds: int, seed: int, folder: Path) -> dict[str, Any]:
    """Clone (or reuse ``folder/pretrain``), then ``rounds`` self-play rounds of ``spec`` in a
    new ``folder/self_play`` (with the uavspec on ``sys.path``); the stages' wall and CPU
    seconds, also written to ``folder/timing.json``."""
    from uavspec.selfplay.loop import SelfPlayRun
    from uavspec.selfplay.pretrain import run_pretrain
    from uavspec.selfplay.spec import FleetStudy, load_fleet_study

    data = load_fleet_study(spec, {"seed": seed}).model_dump()
    data["ppo"]["rounds"] = rounds
    study = FleetStudy.model_validate(data)
    shutil.rmtree(folder / "self_play", ignore_errors=True)
    clock = _Clock()
    initial, _ = run_pretrain(study, folder / "pretrain")
    timing = {"pretrain": clock.lap()}
    loop = SelfPlayRun(study, folder / "self_play", initial=initial)
    timing["self_play_setup"] = clock.lap()
    for round_ in range(1, rounds + 1):
        loop.play_round(round_)
        timing[f"round {round_}"] = clock.lap()
    loop.run()  # no rounds left: writes the final policy
    (folder / "timing.json").write_text(json.dumps(timing, indent=1), encoding="utf-8")
    return timing


class _Clock:
    """Wall and CPU seconds since the last lap."""

    def __init__(self) -> None:
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def lap(self) -> tuple[float, float]:
        wall, cpu = time.perf_counter(), time.process_time()
        out = (wall - self.wall, cpu - self.cpu)
        self.wall, self.cpu = wall, cpu
        return out


def _same_policy(a: Path, b: Path) -> bool:
    import torch

    first, second = (torch.load(p, weights_only=False)["modules"]["net"] for p in (a, b))
    return first.keys() == second.keys() and all(torch.equal(first[k], second[k]) for k in first)


def versus(args: argparse.Namespace) -> int:
    """Both checkouts in turn (``--repeat`` times, the cloning stage kept after the first),
    then their times side by side (medians) and their files compared."""
    checkouts = {"reference": Path(args.reference).resolve(), "this": ROOT}
    out = Path(args.out)
    for name in checkouts:
        shutil.rmtree(out / name, ignore_errors=True)
    timings: dict[str, list[dict[str, Any]]] = {name: [] for name in checkouts}
    for _ in range(args.repeat):
        for name, path in checkouts.items():
            cmd = [sys.executable, __file__, "--run", "--spec", str(args.spec)]
            cmd += ["--rounds", str(args.rounds), "--seed", str(args.seed)]
            cmd += ["--out", str(out / name)]
            env = {**os.environ, "PYTHONPATH": str(path)}
            subprocess.run(cmd, env=env, cwd=path, check=True)
            timings[name].append(json.loads((out / name / "timing.json").read_text("utf-8")))
    print(f"{Path(args.spec).name}, seed {args.seed}, median of {args.repeat} alternating runs")
    print(f"  {'stage':16s} {'wall s: reference':>18s} {'this':>7s} {'x':>6s}   cpu s: ref   this")
    for stage in timings["reference"][0]:
        runs = {n: [t[stage] for t in ts if stage in t] for n, ts in timings.items()}
        if stage == "pretrain":  # computed by the first run only, then reused
            runs = {n: r[:1] for n, r in runs.items()}
        (rw, rc), (tw, tc) = (np.median(np.array(runs[n]), axis=0) for n in checkouts)
        print(f"  {stage:16s} {rw:18.2f} {tw:7.2f} {rw / tw:5.2f}x {rc:12.2f} {tc:6.2f}")
    status = 0
    for name in SAME_BYTES:
        same = (out / "reference" / name).read_bytes() == (out / "this" / name).read_bytes()
        print(f"  {name}: {'identical' if same else 'DIFFERS'}")
        status |= not same
    final = "self_play/final.pt"
    same = _same_policy(out / "reference" / final, out / "this" / final)
    print(f"  {final} tensors: {'identical' if same else 'DIFFER'}")
    return status | (not same)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", help="the other checkout's root")
    parser.add_argument("--run", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--spec", type=Path, default=ROOT / "specs/song2023/pbdb.yaml")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeat", type=int, default=1, help="runs of each, alternating")
    parser.add_argument("--out", default=str(ROOT / "runs" / "bench_selfplay"))
    args = parser.parse_args(argv)
    if args.run:
        run(args.spec, args.rounds, args.seed, Path(args.out))
        return 0
    if not args.reference:
        parser.error("--reference is required")
    return versus(args)


if __name__ == "__main__":
    raise SystemExit(main())
