"""Bit identity of the step path against another checkout: the same seeded envs, step by step.

A reference process (this file with ``--emit``, run with ``PYTHONPATH`` set to the reference
checkout, e.g. ``git worktree add --detach ../uavspec-main main``) steps each spec with random
actions (drawn a little beyond [-1, 1], so clipping is exercised) and streams every step's
record over a pipe; this process steps the same envs with this checkout's code and compares
every array of every record byte for byte (dtype, shape and bytes: -0.0 and nan included;
object arrays by their items). A one-agent spec runs as ``make_vec_env`` (its autoreset
included) and, with ``--game``, as a :class:`~uavspec.envs.game.BatchedGame` too; a spec of
several agents as a game, finished games reset by mask. A record holds the observations,
rewards, terminations, truncations, every array of the infos and, after each step, the states
of the random generators (scenario, wind, observation noise, reward weights, randomiser).
The first difference is printed and the script exits 1. The backend is the process-wide one
(``UAVSPEC_SIM_BACKEND``), the same in both processes. A checkout older than the quadrotor's
contiguous heading (:func:`uavspec.sim.rotation.heading`) is not reproducible run to run on the
numpy backend (numpy's arctan2 on strided views took another path by where memory landed):
check such a reference against itself first.

Usage::

    python runners/step_identity.py --reference ../uavspec-main [--steps 300]
        [--num-envs 1 7 64 1024] [--specs specs/bench/point_mass.yaml ...] [--game]
"""

from __future__ import annotations

import argparse
import pickle
import sys
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _identity

ROOT = Path(__file__).resolve().parent.parent
SPECS = (
    "specs/bench/point_mass.yaml",
    "specs/quickstart.yaml",
    "specs/bench/quadrotor_rays.yaml",
    "specs/pursuit_1v1.yaml",
    "specs/chen2024/original.yaml",
    "specs/kallstrom2020/recon_base.yaml",
)


def _flat(prefix: str, value: Any, out: dict[str, Any]) -> None:
    """Every array of ``value`` (nested dicts of arrays, numbers, strings) under dotted keys."""
    if isinstance(value, Mapping):
        out[f"{prefix}.keys"] = np.array(list(value), dtype=str)
        for k, v in value.items():
            _flat(f"{prefix}.{k}", v, out)
    else:
        out[prefix] = value


def _streams(rngs: Mapping[str, np.random.Generator]) -> dict[str, Any]:
    return {f"rng.{k}": pickle.dumps(g.bit_generator.state) for k, g in rngs.items()}


def _randomiser_rngs(randomiser: Any) -> dict[str, np.random.Generator]:
    return {
        f"randomiser.{k}": v
        for k, v in vars(randomiser).items()
        if isinstance(v, np.random.Generator)
    } | {
        f"randomiser.{k}.{j}": g
        for k, v in vars(randomiser).items()
        if isinstance(v, Mapping)
        for j, g in v.items()
        if isinstance(g, np.random.Generator)
    }


def _actions(rng: np.random.Generator, n: int, size: int, goals: int = 0) -> np.ndarray:
    a = rng.uniform(-1.2, 1.2, (n, size)).astype(np.float32)
    if goals:
        a[:, 0] = rng.integers(0, goals, n)
    return a


def play_vector(spec_path: str, n: int, steps: int, seed: int) -> Iterator[dict[str, Any]]:
    import uavspec

    env = uavspec.make_vec_env(ROOT / spec_path, n, seed=seed)
    obs, infos = env.reset(seed=seed)
    rec: dict[str, Any] = {"obs": obs}
    _flat("infos", infos, rec)
    yield rec
    rng = np.random.default_rng(seed + 1)
    for _ in range(steps):
        action = _actions(rng, n, env.sim.action_size)
        obs, reward, terminated, truncated, infos = env.step(action)
        rec = {"obs": obs, "reward": reward, "terminated": terminated, "truncated": truncated}
        _flat("infos", infos, rec)
        sim = env.sim
        rec.update(
            _streams(
                {"scenario": sim.streams.scenario, "wind": sim.streams.wind,
                 "obs": sim.pipeline.rng, "reward": sim.rewards._rng}
                | _randomiser_rngs(sim.randomiser)
            )
        )  # fmt: skip
        yield rec


def play_game(spec_path: str, n: int, steps: int, seed: int) -> Iterator[dict[str, Any]]:
    from uavspec.envs.game import BatchedGame
    from uavspec.spec.loader import load_spec

    game = BatchedGame(load_spec(ROOT / spec_path, several_agents=True), n, seed=seed)
    rec: dict[str, Any] = {}
    _flat("obs", game.reset(), rec)
    yield rec
    rng = np.random.default_rng(seed + 1)
    for _ in range(steps):
        actions = {}
        for a in game.agents:
            s = game.spaces[a]
            actions[a] = _actions(rng, n, s.action_size, len(s.goals))
        out = game.step(actions)
        rec = {}
        for part in ("observation", "reward", "terminated", "truncated", "infos"):
            _flat(part, getattr(out, part), rec)
        rec["done"] = game.done.copy()
        rngs = {"scenario": game.streams.scenario, "wind": game.streams.wind}
        rngs |= {f"obs{g}": p.rng for g, p in enumerate(game.pipelines)}
        rngs |= {f"reward.{k}": r._rng for k, r in game.rewards.items()}
        rec.update(_streams(rngs | _randomiser_rngs(game.randomiser)))
        yield rec
        if game.done.any():
            rec = {}
            _flat("reset", game.reset(game.done), rec)
            yield rec


def runs(args: argparse.Namespace) -> Iterator[tuple[str, Iterator[dict[str, Any]]]]:
    from uavspec.spec.loader import load_spec

    for spec in args.specs:
        agents = len(load_spec(ROOT / spec, several_agents=True).scenario.agents)
        for n in args.num_envs:
            if agents == 1:
                yield f"{spec} vector N={n}", play_vector(spec, n, args.steps, args.seed)
            if agents > 1 or args.game:
                yield f"{spec} game N={n}", play_game(spec, n, args.steps, args.seed)


def emit(args: argparse.Namespace) -> None:
    _identity.emit(runs(args))


def compare(args: argparse.Namespace) -> int:
    cmd = [sys.executable, __file__, "--emit", "--steps", str(args.steps), "--seed", str(args.seed)]
    cmd += ["--num-envs", *map(str, args.num_envs), "--specs", *args.specs]
    cmd += ["--game"] if args.game else []
    return _identity.compare(cmd, args.reference, runs(args))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", help="the reference checkout (its repository root)")
    parser.add_argument("--emit", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--steps", type=int, default=300, help="decision steps per (spec, N)")
    parser.add_argument("--num-envs", type=int, nargs="+", default=[1, 7, 64, 1024])
    parser.add_argument("--specs", nargs="+", default=list(SPECS))
    parser.add_argument("--game", action="store_true", help="one-agent specs as games too")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.emit:  # PYTHONPATH names the reference checkout
        emit(args)
        return 0
    if not args.reference:
        parser.error("--reference is required")
    sys.path.insert(0, str(ROOT))
    return compare(args)


if __name__ == "__main__":
    raise SystemExit(main())
