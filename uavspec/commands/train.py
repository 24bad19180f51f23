"""``uavspec train SPEC --algo NAME``: train one of a spec's algorithms on its envs."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from uavspec.errors import UavspecError, did_you_mean
from uavspec.spec.models import AlgorithmSpec


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train",
        help="train one algorithm of a spec",
        description="Train the spec's `algorithms` entry named NAME (its name, or kind) and "
        "write TensorBoard events, metrics.jsonl, perf.jsonl and checkpoint.pt to --out.",
    )
    p.add_argument("spec", help="spec YAML file")
    p.add_argument("--algo", default=None, help="algorithm label (name or kind); needed if >1")
    p.add_argument("--stage", default=None, help="curriculum stage name or index")
    p.add_argument("--timesteps", type=int, default=None, help="override total_timesteps")
    p.add_argument("--seed", type=int, default=None, help="run seed (default: the spec's seed)")
    p.add_argument("--out", default=None, help="run folder (default: runs/SPEC/ALGO/seedK)")
    p.add_argument("--init-from", default=None, help="checkpoint to start from")
    p.add_argument("--device", default=None, help="cpu, cuda or auto (default: the config's)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def pick_algorithm(algorithms: list[AlgorithmSpec], name: str | None) -> AlgorithmSpec:
    """The entry labelled ``name`` (or the only one when ``name`` is None)."""
    labels = [a.label for a in algorithms]
    if not algorithms:
        raise UavspecError("the spec has no `algorithms` entry to train")
    if name is None:
        if len(algorithms) == 1:
            return algorithms[0]
        raise UavspecError(f"--algo is needed: the spec has {', '.join(labels)}")
    for algo in algorithms:
        if algo.label == name:
            return algo
    raise UavspecError(
        f"--algo must name one of the spec's algorithms ({', '.join(labels)}), but got "
        f"--algo={name!r}{did_you_mean(name, labels)}"
    )


def run(args: argparse.Namespace) -> int:
    from gymnasium.vector import AutoresetMode

    from uavspec.algos import algorithm_config, train
    from uavspec.envs.factory import make_vec_env
    from uavspec.envs.multi_vector import make_game_vec_env
    from uavspec.envs.stages import spec_for_stage
    from uavspec.spec._game_checks import is_game
    from uavspec.spec.loader import load_spec

    spec = load_spec(args.spec)
    entry = pick_algorithm(list(spec.algorithms), args.algo)
    config = algorithm_config(entry)
    seed = spec.seed if args.seed is None else args.seed
    out = Path(args.out) if args.out else Path("runs") / spec.name / entry.label / f"seed{seed}"
    stage = args.stage

    game = is_game(spec)

    def make_env(num_envs: int, env_seed: int) -> Any:  # a VectorEnv, or a game's
        if game:  # the roles of an `independent` entry play N games
            return make_game_vec_env(spec_for_stage(spec, stage), num_envs, seed=env_seed)
        return make_vec_env(
            spec, num_envs, seed=env_seed, stage=stage, autoreset_mode=AutoresetMode.SAME_STEP
        )

    result = train(
        config,
        make_env,
        seed=seed,
        logdir=out,
        total_timesteps=args.timesteps,
        init_from=Path(args.init_from) if args.init_from else None,
        device=args.device or str(getattr(config, "device", "cpu")),
        progress=not args.no_progress,
    )
    print_summary(entry.label, result.final_metrics, result.checkpoint, out)
    return 0


def print_summary(label: str, metrics: dict[str, float], checkpoint: Path, out: Path) -> None:
    from rich.table import Table

    from uavspec._console import console

    table = Table(title=f"uavspec train: {label}", show_header=True)
    table.add_column("metric")
    table.add_column("value", justify="right")
    for name, value in sorted(metrics.items()):
        table.add_row(name, f"{value:,.4g}")
    printer = console()
    printer.print(table)
    printer.print(
        f"checkpoint: {checkpoint}\nlogs:       {out} (tensorboard --logdir {out})", markup=False
    )
