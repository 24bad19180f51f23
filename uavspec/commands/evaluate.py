"""``uavspec evaluate CHECKPOINT SPEC``: evaluate a saved policy on a spec and print the table.

The spec may be any spec (or curriculum stage) whose observation and action sizes match the
checkpoint's; otherwise a :class:`~uavspec.errors.CompatibilityError` names both sizes and
both observation layouts. ``--set`` overrides apply last, over a stage's or a scenario's own.
``--scenario NAME`` evaluates one scenario of the study spec's evaluation set exactly as
``uavspec run`` does: the run's evaluation seed, episodes, layouts, envs and action mode
(each can still be changed by its option), so a run's checkpoint gives its results.json entry.

A game's checkpoint (several roles) plays K games of a spec of several agents: every team's
wins with a Wilson interval, ties, outcome counts and each role's mean return. ``--play
AGENT=SOURCE`` gives an agent another policy: a checkpoint (``path``, or ``path#role`` for a
role of a game checkpoint) or a script (``script:evade,other=pursuer``), so checkpoints of
different runs (one per role) meet in the same games.
"""

from __future__ import annotations

import argparse
import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from uavspec.commands._options import add_set_argument
from uavspec.commands._scenario import add_scenario_arguments
from uavspec.errors import CompatibilityError, UavspecError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "evaluate",
        help="evaluate a checkpoint on a spec (success rate, outcomes, path, smoothness)",
        description="Run a saved policy for N episodes on SPEC (deterministic actions unless "
        "--stochastic) and print successes with a 95 % interval (Wilson; a bootstrap over "
        "layouts for a scenario with fixed layouts), failures by outcome, mean return, time to "
        "target, path length and control smoothness. --set values apply last.",
    )
    p.add_argument("checkpoint", help="checkpoint.pt written by a trainer")
    p.add_argument("spec", help="spec YAML file")
    p.add_argument(
        "--episodes", type=int, default=None, help="episodes (default 100; a scenario's own)"
    )
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        help="env seed (default: the spec's seed; with --scenario the run's evaluation seed)",
    )
    add_scenario_arguments(p)
    p.add_argument(
        "--num-envs", type=int, default=None, help="envs stepped at once (default min(N, 100))"
    )
    p.add_argument("--stochastic", action="store_true", help="sample actions (default: mean)")
    p.add_argument(
        "--play",
        action="append",
        default=[],
        metavar="AGENT=SOURCE",
        help="a game's agent played by SOURCE: a checkpoint path (path#role for a role of a "
        "game checkpoint) or script:NAME[,key=value...]; repeatable",
    )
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
    from rich.table import Table

    from uavspec._console import console
    from uavspec.report.table import format_cell
    from uavspec.report.tables import EVALUATION_ROWS, evaluation_values

    values = evaluation_values(record)
    table = Table(title=title, show_header=True)
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key, label in EVALUATION_ROWS:
        table.add_row(label, format_cell(values[key]))
    console().print(table)


def _scenario_record(args: argparse.Namespace, overrides: dict[str, Any]) -> dict[str, Any]:
    """The results.json evaluation of ``--scenario`` as ``uavspec run`` computes it."""
    from dataclasses import replace

    from uavspec.algos import load_policy
    from uavspec.commands._scenario import evaluation_scenario, evaluation_seed
    from uavspec.study.final import scenario_envs
    from uavspec.study.scenarios import evaluate_scenario

    if args.stage is not None:
        raise UavspecError("give --stage or --scenario, not both (a scenario names its spec)")
    plan, scenario = evaluation_scenario(args.spec, args.scenario, overrides, quick=args.quick)
    episodes = scenario.episodes if args.episodes is None else args.episodes
    if scenario.layouts is not None and episodes % scenario.layouts:
        raise UavspecError(
            f"--episodes must be a multiple of the scenario's {scenario.layouts} layouts, but "
            f"got --episodes={episodes}"
        )
    scenario = replace(scenario, episodes=episodes)
    seed = evaluation_seed(plan) if args.seed is None else args.seed
    deterministic = plan.evaluation.deterministic and not args.stochastic
    policy = load_policy(Path(args.checkpoint), seed=seed)
    record = evaluate_scenario(
        policy,
        scenario,
        seed=seed,
        num_envs=args.num_envs or scenario_envs(plan.evaluation, scenario),
        deterministic=deterministic,
        trajectories=0,
    )
    record.update(checkpoint=str(args.checkpoint), deterministic=deterministic)
    return record


def _spec_record(args: argparse.Namespace, overrides: dict[str, Any]) -> dict[str, Any]:
    """The evaluation of the spec (or its ``--stage``), ``--set`` applied last."""
    from uavspec.algos import load_policy
    from uavspec.commands._scenario import stage_spec
    from uavspec.envs.factory import make_vec_env
    from uavspec.study.evaluate import evaluate

    episodes = 100 if args.episodes is None else args.episodes
    num_envs = args.num_envs if args.num_envs is not None else min(episodes, 100)
    spec = stage_spec(args.spec, args.stage, overrides)
    seed = spec.seed if args.seed is None else args.seed
    policy = load_policy(Path(args.checkpoint), seed=seed)
    env = make_vec_env(spec, num_envs, seed=seed)
    env_sizes = (env.sim.observation_size, env.sim.action_size)
    check_compatible(
        (policy.observation_size, policy.action_size),
        env_sizes,
        policy.metadata.get("observation_layout"),
        env.observation_layout,
    )
    deterministic = not args.stochastic
    result = evaluate(env, lambda obs: policy.act(obs, deterministic=deterministic), episodes)
    scenario = spec.name if args.stage is None else f"{spec.name}:{args.stage}"
    record = evaluation_record(result, scenario)
    record.update(checkpoint=str(args.checkpoint), seed=seed, deterministic=deterministic)
    return record


def parse_play(entries: Sequence[str]) -> dict[str, dict[str, Any]]:
    """``--play`` entries as agent -> policy source mapping (see the module docstring)."""
    from uavspec.policies.sources import source_from_text

    out: dict[str, dict[str, Any]] = {}
    for entry in entries:
        agent, sep, source = entry.partition("=")
        if not sep or not agent or not source:
            raise UavspecError(f"--play needs AGENT=SOURCE, but got {entry!r}")
        try:
            out[agent] = source_from_text(source)
        except UavspecError as error:
            raise UavspecError(f"--play {entry!r}: {error}") from None
    return out


def _game_record(args: argparse.Namespace, overrides: dict[str, Any]) -> dict[str, Any]:
    """K games of the spec (or its ``--stage`` / ``--scenario``: then with the envs per batch
    and the actions of the run's final test) played by the checkpoint's roles, ``--play``
    sources replacing an agent's."""
    from dataclasses import replace

    from uavspec.algos.independent.checkpoint import fixed_source_policy, game_members
    from uavspec.algos.independent.members import Fixed
    from uavspec.commands._scenario import evaluation_scenario, evaluation_seed, stage_spec
    from uavspec.study.final import scenario_envs
    from uavspec.study.game_scenarios import evaluate_games, is_game_checkpoint

    play = parse_play(args.play)
    if args.scenario is not None:
        plan, scenario = evaluation_scenario(args.spec, args.scenario, overrides, quick=args.quick)
        spec, name = scenario.spec, scenario.description
        episodes = scenario.episodes if args.episodes is None else args.episodes
        seed = evaluation_seed(plan) if args.seed is None else args.seed
        # the run's final test: its envs per batch (the batches decide the games) and actions
        default_envs = scenario_envs(plan.evaluation, replace(scenario, episodes=episodes))
        deterministic = plan.evaluation.deterministic and not args.stochastic
    else:
        spec = stage_spec(args.spec, args.stage, overrides)
        name = spec.name if args.stage is None else f"{spec.name}:{args.stage}"
        episodes = 100 if args.episodes is None else args.episodes
        seed = spec.seed if args.seed is None else args.seed
        default_envs = min(episodes, 100)
        deterministic = not args.stochastic
    checkpoint = Path(args.checkpoint)
    from_game = is_game_checkpoint(checkpoint)

    def members_of(env: Any, batch_seed: int) -> list[Any]:
        unknown = [a for a in play if a not in env.agents]
        if unknown:
            raise UavspecError(f"--play names {unknown}, not agents of {spec.name!r}")
        members: list[Any] = []
        if from_game:
            for member in game_members(checkpoint, env, seed=batch_seed):
                kept = tuple(a for a in member.agents if a not in play)
                if kept:
                    policies = {a: member.policies[a] for a in kept}
                    members.append(Fixed(member.name, kept, policies))
        else:  # a one-agent checkpoint plays every agent --play does not name
            rest = tuple(a for a in env.agents if a not in play)
            source = {"kind": "checkpoint", "path": str(checkpoint)}
            if rest:
                members.append(
                    Fixed("checkpoint", rest, fixed_source_policy(source, rest, env, batch_seed))
                )
        for agent, source in play.items():
            members.append(
                Fixed(agent, (agent,), fixed_source_policy(source, (agent,), env, batch_seed))
            )
        missing = [a for a in env.agents if not any(a in m.agents for m in members)]
        if missing:
            raise UavspecError(f"agents {missing} have no policy: give them --play AGENT=SOURCE")
        return members

    num_envs = args.num_envs if args.num_envs is not None else default_envs
    record = evaluate_games(
        spec, members_of, episodes=episodes, seed=seed, num_envs=num_envs,
        deterministic=deterministic,
    )  # fmt: skip
    record.update(scenario=name, checkpoint=str(checkpoint), play=args.play)
    return record


def print_game_evaluation(record: dict[str, Any], title: str) -> None:
    """Games, each team's wins with intervals, ties, outcomes and returns, with rich."""
    from rich.table import Table

    from uavspec._console import console

    table = Table(title=title, show_header=True)
    table.add_column("metric")
    table.add_column("value", justify="right")
    n = record["episodes"]
    table.add_row("games", str(n))

    def share(entry: dict[str, Any]) -> str:
        low, high = entry["interval"]
        return f"{entry['count']}/{n} ({entry['rate']:.0%}) [{low:.2f}, {high:.2f}]"

    for team, entry in record["wins"].items():
        table.add_row(f"wins: {team}", share(entry))
    table.add_row("ties", share(record["ties"]))
    for outcome, count in record["outcomes"].items():
        table.add_row(f"outcome: {outcome}", str(count))
    for role, value in record["returns_by_role"].items():
        table.add_row(f"mean return: {role}", f"{value:.2f}")
    for agent, objectives in (record.get("objectives_by_agent") or {}).items():
        for name, entry in objectives.items():
            table.add_row(f"{name} per game: {agent}", f"{entry['mean']:.2f} ± {entry['std']:.2f}")
    table.add_row("mean length [steps]", f"{record['mean_length']:.1f}")
    console().print(table)


def run(args: argparse.Namespace) -> int:
    from uavspec.commands._options import parse_overrides

    if args.episodes is not None and args.episodes < 1:
        raise UavspecError(f"--episodes must be >= 1, but got --episodes={args.episodes}")
    if args.num_envs is not None and args.num_envs < 1:
        raise UavspecError(f"--num-envs must be >= 1, but got --num-envs={args.num_envs}")
    overrides = parse_overrides(args.overrides)
    from uavspec.study.game_scenarios import is_game_checkpoint

    if is_game_checkpoint(Path(args.checkpoint)) or args.play:
        record = _game_record(args, overrides)
        print_game_evaluation(record, f"uavspec evaluate: {Path(args.checkpoint).name} on "
                              f"{record['scenario']}")  # fmt: skip
        if args.json:
            out = Path(args.json)
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
        return 0
    if args.scenario is not None:
        record = _scenario_record(args, overrides)
    else:
        record = _spec_record(args, overrides)
    name = Path(args.checkpoint).name
    print_evaluation(record, f"uavspec evaluate: {name} on {record['scenario']}")
    if args.json:
        out = Path(args.json)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {out}")
    return 0
