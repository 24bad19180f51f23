"""Decision-step throughput of the fleet game (:class:`uavspec.fleet.env.BatchedFleet`).

Both sides play random commands drawn from their masks; finished games are reset. Prints game
decision steps per second (N games x steps / wall time, commands and observations included),
the median over rounds, and the outcome statistics of the random games that finished.

Usage::

    python runners/bench_fleet.py [--game specs/song2023/game_small.yaml] [--num-envs 256]
                                  [--steps 120] [--rounds 3] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from uavspec.fleet.env import STATISTICS, BatchedFleet  # noqa: E402
from uavspec.fleet.loader import load_fleet_game  # noqa: E402
from uavspec.fleet.observe import sample_commands  # noqa: E402


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--game", default=str(ROOT / "specs/song2023/game_small.yaml"))
    parser.add_argument("--num-envs", type=int, default=256)
    parser.add_argument("--steps", type=int, default=120, help="decision steps per round")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    game = load_fleet_game(args.game)
    env = BatchedFleet(game, args.num_envs, args.seed)
    rng = np.random.default_rng(args.seed)
    obs = env.reset()
    rates, finished = [], []
    for _ in range(args.rounds):
        start = time.perf_counter()
        for _ in range(args.steps):
            out = env.step({side: sample_commands(obs[side], rng) for side in obs})
            obs = out.observations
            ended = out.infos["ended"]
            if ended.any():
                finished.append({k: v[ended] for k, v in out.infos["stats"].items()})
                finished[-1]["score"] = out.infos["score"][ended]
                finished[-1]["winner"] = env.state.winner[ended, None]
            if env.done.any():
                obs = env.reset(env.done)
        rates.append(args.num_envs * args.steps / (time.perf_counter() - start))
    print(f"{args.game}: N={args.num_envs}, {args.steps} steps x {args.rounds} rounds")
    print(f"decision steps/s (median of rounds): {np.median(rates):,.0f}")
    if finished:
        stats = {k: np.concatenate([f[k] for f in finished]) for k in finished[0]}
        winner = stats.pop("winner")[:, 0]
        print(
            f"{winner.size} random-vs-random games finished; red/blue/draw wins:",
            np.bincount(winner, minlength=3).tolist(),
        )
        for k in (*STATISTICS, "score"):
            print(
                f"  {k:16s} mean red {stats[k][:, 0].mean():8.2f}  blue {stats[k][:, 1].mean():8.2f}"
            )


if __name__ == "__main__":
    main()
