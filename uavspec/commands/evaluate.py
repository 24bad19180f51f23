"""``uavspec evaluate CHECKPOINT SPEC``: evaluate a saved policy on a spec and print the table.

The spec may be any spec (or curriculum stage) whose observation and action sizes match the
checkpoint's; otherwise a :class:`~uavspec.errors.CompatibilityError` names both sizes and
both observation layouts.
"""

from __future__ import annotations

import argparse
import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from uavspec.commands._options import add_set_argument
from uavspec.errors import CompatibilityError, UavspecError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "evaluate",
        help="evaluate a checkpoint on a spec (success rate, outcomes, path, smoothness)",
        description="Run a saved policy for N episodes on SPEC (deterministic actions unless "
        "--stochastic) and print successes with a Wilson 95 % interval, failures by outcome, "
        "mean return, time to target, path length and control smoothness.",
    )
    p.add_argument("checkpoint", help="checkpoint.pt written by a trainer")
    p.add_argument("spec", help="spec YAML file")
    p.add_argument("--episodes", type=int, default=100, help="episodes to run (default 100)")
    p.add_argument("--seed", type=int, default=None, help="env seed (default: the spec's seed)")
    p.add_argument("--stage", default=None, help="curriculum stage name or index")
    p.add_argument(
        "--num-envs", type=int, default=None, help="envs stepped at once (default min(N, 100))"
    )
    p.add_argument("--stochastic", action="store_true", help="sample actions (default: mean)")
    add_set_argument(p)
    p.add_argument("--json", default=None, metavar="FILE", help="also save the table as JSON")
    p.set_defaults(func=run)


_SLICE_TEXT = re.compile(r"^\('(?P<name>[^']*)', slice\((?P<start>\d+), (?P<stop>\d+), None\)\)$")
"""A (name, slice) entry as a checkpoint stores it: ``"('imu.velocity', slice(5, 8, None))"``."""


def _layout_names(layout: Sequence[Any] | None) -> list[str] | None:
    """Observation layout entries as ``name[start:stop]`` (from (name, slice) tuples or the
    checkpoint's text of them); other entries as they are."""
    if layout is None:
        return None
    names = []
    for entry in layout:
        if isinstance(entry, tuple) and len(entry) == 2 and isinstance(entry[1], slice):
            names.append(f"{entry[0]}[{entry[1].start}:{entry[1].stop}]")
        elif isinstance(entry, str) and (match := _SLICE_TEXT.match(entry)):
            names.append(f"{match['name']}[{match['start']}:{match['stop']}]")
        else:
            names.append(str(entry))
    return names


def check_compatible(
    policy_sizes: tuple[int, int],
    env_sizes: tuple[int, int],
    policy_layout: Sequence[Any] | None = None,
    env_layout: Sequence[Any] | None = None,
) -> None:
    """Raise :class:`CompatibilityError` unless (observation, action) sizes are equal."""
    (po, pa), (eo, ea) = policy_sizes, env_sizes
    if (po, pa) == (eo, ea):
        return
    lines = [
        f"the checkpoint does not fit the spec: observation size {po} (checkpoint) vs {eo} "
        f"(spec), action size {pa} (checkpoint) vs {ea} (spec)"
    ]
    ours, theirs = _layout_names(policy_layout), _layout_names(env_layout)
    if ours is not None:
        lines.append(f"checkpoint observation layout: {', '.join(ours)}")
    if theirs is not None:
        lines.append(f"spec observation layout: {', '.join(theirs)}")
    raise CompatibilityError("\n".join(lines))


def evaluation_record(evaluation: Any, scenario: str) -> dict[str, Any]:
    """An :class:`~uavspec.study.evaluate.Evaluation` as results.json's evaluation dict."""
    record = {"scenario": scenario, **evaluation.as_dict()}
    record["success_interval"] = list(record["success_interval"])
    return record


def print_evaluation(record: dict[str, Any], title: str) -> None:
    """The effectiveness table (one column) with rich."""
    from rich.console import Console
    from rich.table import Table

    from uavspec.report.table import format_cell
    from uavspec.report.tables import EVALUATION_ROWS, evaluation_values

    values = evaluation_values(record)
    table = Table(title=title, show_header=True)
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key, label in EVALUATION_ROWS:
        table.add_row(label, format_cell(values[key]))
    Console().print(table)


def run(args: argparse.Namespace) -> int:
    from uavspec.algos import load_policy
    from uavspec.commands._options import parse_overrides
    from uavspec.envs.factory import make_vec_env
    from uavspec.spec.loader import load_spec
    from uavspec.study.evaluate import evaluate

    if args.episodes < 1:
        raise UavspecError(f"--episodes must be >= 1, but got --episodes={args.episodes}")
    num_envs = args.num_envs if args.num_envs is not None else min(args.episodes, 100)
    if num_envs < 1:
        raise UavspecError(f"--num-envs must be >= 1, but got --num-envs={num_envs}")
    spec = load_spec(args.spec, parse_overrides(args.overrides))
    seed = spec.seed if args.seed is None else args.seed
    policy = load_policy(Path(args.checkpoint), seed=seed)
    env = make_vec_env(spec, num_envs, stage=args.stage, seed=seed)
    env_sizes = (env.sim.observation_size, env.sim.action_size)
    check_compatible(
        (policy.observation_size, policy.action_size),
        env_sizes,
        policy.metadata.get("observation_layout"),
        env.observation_layout,
    )
    deterministic = not args.stochastic
    result = evaluate(env, lambda obs: policy.act(obs, deterministic=deterministic), args.episodes)
    scenario = spec.name if args.stage is None else f"{spec.name}:{args.stage}"
    record = evaluation_record(result, scenario)
    record.update(checkpoint=str(args.checkpoint), seed=seed, deterministic=deterministic)
    print_evaluation(record, f"uavspec evaluate: {Path(args.checkpoint).name} on {scenario}")
    if args.json:
        out = Path(args.json)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {out}")
    return 0
