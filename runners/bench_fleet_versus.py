"""Fleet-game throughput of this checkout beside another's, in one run: ``bench_fleet.py`` of
each checkout in turn (a process each, alternating, so both see the same machine load).

Prints, for each N, each checkout's decision steps per second (the median over ``--repeat``
runs, each the median of ``bench_fleet.py``'s rounds) and their ratio.

Usage::

    python runners/bench_fleet_versus.py --reference ../uavspec-main [--num-envs 8 32 256]
        [--game specs/song2023/game_small.yaml] [--steps 120] [--rounds 3] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RATE = re.compile(r"decision steps/s \(median of rounds\): ([\d,.]+)")


def rate(checkout: Path, game: str, n: int, steps: int, rounds: int) -> float:
    """Decision steps/s of ``checkout``'s ``runners/bench_fleet.py`` (its own process)."""
    cmd = [sys.executable, str(checkout / "runners" / "bench_fleet.py"), "--game", game]
    cmd += ["--num-envs", str(n), "--steps", str(steps), "--rounds", str(rounds)]
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    out = subprocess.run(cmd, env=env, cwd=checkout, capture_output=True, text=True, check=True)
    found = RATE.search(out.stdout)
    if found is None:
        raise RuntimeError(f"no rate in the output of {cmd}:\n{out.stdout}{out.stderr}")
    return float(found.group(1).replace(",", ""))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", required=True, help="the other checkout's root")
    parser.add_argument("--num-envs", type=int, nargs="+", default=[8, 32, 256])
    parser.add_argument("--game", default=str(ROOT / "specs/song2023/game_small.yaml"))
    parser.add_argument("--steps", type=int, default=120)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=3, help="runs of each, alternating")
    args = parser.parse_args(argv)
    checkouts = {"reference": Path(args.reference).resolve(), "this": ROOT}
    for name, path in checkouts.items():
        head = subprocess.run(
            ["git", "log", "-1", "--format=%h %s"], cwd=path, capture_output=True, text=True
        )
        print(f"{name:9s} {path}: {head.stdout.strip()[:72]}")
    rates: dict[tuple[str, int], list[float]] = {}
    for _ in range(args.repeat):
        for n in args.num_envs:
            for name, path in checkouts.items():
                rates.setdefault((name, n), []).append(
                    rate(path, args.game, n, args.steps, args.rounds)
                )
    print(f"{Path(args.game).name}: decision steps/s, median of {args.repeat} alternating runs")
    print(f"{'N':>5s} {'reference':>11s} {'this':>11s} {'speed-up':>9s}")
    for n in args.num_envs:
        ref, this = np.median(rates["reference", n]), np.median(rates["this", n])
        print(f"{n:5d} {ref:11,.0f} {this:11,.0f} {this / ref:8.2f}x")


if __name__ == "__main__":
    main()
