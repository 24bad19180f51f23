"""Wall time of a fleet self-play study's first rounds, this checkout beside another's.

Each checkout runs, in its own process one after the other, the study's cloning stage and its
first ``--rounds`` self-play rounds (:func:`~uavspec.selfplay.pretrain.run_pretrain`, then
:class:`~uavspec.selfplay.loop.SelfPlayRun`: the initial archive's gauge and learning-curve
point, then the rounds) in ``OUT/<name>``, with the same seed. Printed: each stage's seconds
and each round's (the loop's ``perf.jsonl``), side by side. Then the files both wrote are
compared: ``rounds.jsonl``, ``curve.jsonl``, ``archive.json``, ``pool_history.json`` and the
cloning report must be the same bytes (no timing in them: times go to ``perf.jsonl``), and the
final policies' tensors equal. Exits 1 on a difference.

Usage::

    python runners/bench_selfplay.py --reference /tmp/wt-fleet-ref [--spec specs/song2023/pbdb.yaml]
        [--rounds 2] [--seed 0] [--out /tmp/bench_selfplay]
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

ROOT = Path(__file__).resolve().parent.parent
SAME_BYTES = (
    "pretrain/report.json",
    "self_play/rounds.jsonl",
    "self_play/curve.jsonl",
    "self_play/archive.json",
    "self_play/pool_history.json",
)


def run(spec: Path, rounds: int, seed: int, folder: Path) -> dict[str, Any]:
    """Clone, then ``rounds`` self-play rounds of ``spec`` in ``folder`` (with the uavspec on
    ``sys.path``); the stages' seconds, also written to ``folder/timing.json``."""
    from uavspec.selfplay.loop import SelfPlayRun
    from uavspec.selfplay.pretrain import run_pretrain
    from uavspec.selfplay.spec import FleetStudy, load_fleet_study

    data = load_fleet_study(spec, {"seed": seed}).model_dump()
    data["ppo"]["rounds"] = rounds
    study = FleetStudy.model_validate(data)
    started = time.perf_counter()
    initial, _ = run_pretrain(study, folder / "pretrain")
    cloned = time.perf_counter()
    loop = SelfPlayRun(study, folder / "self_play", initial=initial)
    ready = time.perf_counter()
    loop.run()
    done = time.perf_counter()
    perf = (folder / "self_play" / "perf.jsonl").read_text(encoding="utf-8").splitlines()
    timing = {
        "pretrain_s": cloned - started,
        "self_play_setup_s": ready - cloned,
        "rounds_s": [json.loads(line)["seconds"] for line in perf],
        "self_play_s": done - ready,
    }
    (folder / "timing.json").write_text(json.dumps(timing, indent=1), encoding="utf-8")
    return timing


def _same_policy(a: Path, b: Path) -> bool:
    import torch

    first, second = (torch.load(p, weights_only=False)["modules"]["net"] for p in (a, b))
    return first.keys() == second.keys() and all(torch.equal(first[k], second[k]) for k in first)


def versus(args: argparse.Namespace) -> int:
    """Both checkouts in turn, then their times side by side and their files compared."""
    checkouts = {"reference": Path(args.reference).resolve(), "this": ROOT}
    timings = {}
    for name, path in checkouts.items():
        folder = Path(args.out) / name
        shutil.rmtree(folder, ignore_errors=True)
        cmd = [sys.executable, __file__, "--run", "--spec", str(args.spec)]
        cmd += ["--rounds", str(args.rounds), "--seed", str(args.seed), "--out", str(folder)]
        env = {**os.environ, "PYTHONPATH": str(path)}
        subprocess.run(cmd, env=env, cwd=path, check=True)
        timings[name] = json.loads((folder / "timing.json").read_text(encoding="utf-8"))
    ref, this = timings["reference"], timings["this"]
    print(f"{Path(args.spec).name}, seed {args.seed}: seconds (reference / this / speed-up)")
    rows = [("pretrain", ref["pretrain_s"], this["pretrain_s"])]
    rows.append(("self-play setup", ref["self_play_setup_s"], this["self_play_setup_s"]))
    rows += [
        (f"round {k + 1}", a, b)
        for k, (a, b) in enumerate(zip(ref["rounds_s"], this["rounds_s"], strict=True))
    ]
    for label, a, b in rows:
        print(f"  {label:16s} {a:8.2f} {b:8.2f} {a / b:6.2f}x")
    status = 0
    out = Path(args.out)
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
    parser.add_argument("--out", default="/tmp/bench_selfplay")
    args = parser.parse_args(argv)
    if args.run:
        run(args.spec, args.rounds, args.seed, Path(args.out))
        return 0
    if not args.reference:
        parser.error("--reference is required")
    return versus(args)


if __name__ == "__main__":
    raise SystemExit(main())
