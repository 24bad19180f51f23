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
import sys
from collections.abc import Iterator
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _identity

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


def runs(args: argparse.Namespace) -> Iterator[tuple[str, Iterator[dict[str, Any]]]]:
    """Every (game, N) of ``args``, named, with its records."""
    for game in args.games:
        for n in args.num_envs:
            yield f"{game} N={n}", play(game, n, args.steps, args.seed)


def emit(args: argparse.Namespace) -> None:
    """The reference side: stream the records of every (game, N) to stdout."""
    _identity.emit(runs(args))


def compare(args: argparse.Namespace) -> int:
    """Run the reference, replay here, compare every record; 0 when all are identical."""
    cmd = [sys.executable, __file__, "--emit", "--steps", str(args.steps), "--seed", str(args.seed)]
    cmd += ["--num-envs", *map(str, args.num_envs), "--games", *args.games]
    return _identity.compare(cmd, args.reference, runs(args))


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
