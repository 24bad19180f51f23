"""Bit identity of the fleet game against another checkout: the same seeded games, step by step.

A reference process (this file with ``--emit``, run with ``PYTHONPATH`` set to the reference
checkout, e.g. ``git worktree add --detach ../uavspec-main main``) plays
:class:`~uavspec.fleet.env.BatchedFleet` games with random commands drawn from its masks
(:func:`~uavspec.fleet.observe.sample_commands`), resetting finished games, and streams every
step's record over a pipe: the whole state, both sides' observations (entities, masks), rewards,
terminations, truncations and infos (outcome, winner, ended, score, stats), and the commands.
This process plays the same games with this checkout's code (its commands drawn the same way,
so they are the reference's as long as everything before them is) and compares every array of
every record with ``np.array_equal`` and byte for byte (dtype, shape and bytes: -0.0 and nan
included). The first difference is printed and the script exits 1.

Usage::

    python runners/fleet_identity.py --reference ../uavspec-main [--steps 300]
        [--num-envs 1 8 32 256] [--games specs/song2023/game_small.yaml ...] [--seed 0]
"""

from __future__ import annotations

import argparse
import os
import pickle
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
GAMES = ("specs/song2023/game_small.yaml", "specs/song2023/game_full.yaml")


def _record(env: Any, out: Any, commands: dict[str, np.ndarray]) -> dict[str, Any]:
    """Every array of one step (``out`` a FleetStep, or a reset's observations)."""
    rec: dict[str, Any] = {f"state.{f.name}": getattr(env.state, f.name) for f in fields(env.state)}
    rec.update({f"commands.{k}": v for k, v in commands.items()})
    observations = out if isinstance(out, dict) else out.observations
    for side, obs in observations.items():
        rec.update({f"obs.{side}.{k}": v for k, v in obs._asdict().items()})
    if not isinstance(out, dict):
        for part in ("rewards", "terminated", "truncated"):
            rec.update({f"{part}.{k}": v for k, v in getattr(out, part).items()})
        infos = dict(out.infos)
        rec.update({f"stats.{k}": v for k, v in infos.pop("stats").items()})
        rec.update({f"infos.{k}": v for k, v in infos.items()})
    return rec


def play(game_path: str, n: int, steps: int, seed: int) -> Iterator[dict[str, Any]]:
    """Each step's record: random masked commands, finished games reset (their new
    observations a record too)."""
    from uavspec.fleet.env import BatchedFleet
    from uavspec.fleet.loader import load_fleet_game
    from uavspec.fleet.observe import sample_commands

    game = load_fleet_game(ROOT / game_path)
    env = BatchedFleet(game, n, seed)
    rng = np.random.default_rng(seed + 1)
    obs = env.reset()
    yield _record(env, obs, {})
    for _ in range(steps):
        commands = {side: sample_commands(obs[side], rng) for side in obs}
        out = env.step(commands)
        yield _record(env, out, commands)
        obs = out.observations
        if env.done.any():
            obs = env.reset(env.done)
            yield _record(env, obs, {})


def _same(a: Any, b: Any) -> bool:
    """Equal arrays, and the same bytes of the same dtype and shape."""
    a, b = np.asarray(a), np.asarray(b)
    same_bytes = a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    return same_bytes and bool(np.array_equal(a, b))


def emit(args: argparse.Namespace) -> None:
    """The reference side: stream the records of every (game, N) to stdout."""
    import uavspec

    out = sys.stdout.buffer
    pickle.dump({"uavspec": uavspec.__file__}, out)
    for game in args.games:
        for n in args.num_envs:
            for rec in play(game, n, args.steps, args.seed):
                pickle.dump(rec, out, protocol=pickle.HIGHEST_PROTOCOL)
    out.flush()


def compare(args: argparse.Namespace) -> int:
    """Run the reference, replay here, compare every record; 0 when all are identical."""
    import uavspec

    env = {**os.environ, "PYTHONPATH": str(Path(args.reference).resolve())}
    cmd = [sys.executable, __file__, "--emit", "--steps", str(args.steps), "--seed", str(args.seed)]
    cmd += ["--num-envs", *map(str, args.num_envs), "--games", *args.games]
    ref = subprocess.Popen(cmd, stdout=subprocess.PIPE, env=env, cwd=args.reference)
    assert ref.stdout is not None
    head = pickle.load(ref.stdout)
    print(f"reference: {head['uavspec']}\nthis:      {uavspec.__file__}")
    for game in args.games:
        for n in args.num_envs:
            started, count, arrays = time.perf_counter(), 0, 0
            for step, mine in enumerate(play(game, n, args.steps, args.seed)):
                theirs = pickle.load(ref.stdout)
                differ = [k for k in theirs if k not in mine or not _same(mine[k], theirs[k])]
                if differ or sorted(theirs) != sorted(mine):
                    print(f"{game} N={n} record {step}: differs in {differ or 'its keys'}")
                    ref.kill()
                    return 1
                count, arrays = count + 1, arrays + len(theirs)
            wall = time.perf_counter() - started
            print(f"{game} N={n}: {count} records, {arrays} arrays identical ({wall:.1f} s)")
    return ref.wait()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", help="the reference checkout (its repository root)")
    parser.add_argument("--emit", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--steps", type=int, default=300, help="decision steps per (game, N)")
    parser.add_argument("--num-envs", type=int, nargs="+", default=[1, 8, 32, 256])
    parser.add_argument("--games", nargs="+", default=list(GAMES))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.emit:
        emit(args)
        return 0
    if not args.reference:
        parser.error("--reference is required")
    sys.path.insert(0, str(ROOT))
    return compare(args)


if __name__ == "__main__":
    raise SystemExit(main())
