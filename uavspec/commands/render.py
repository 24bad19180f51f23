"""``uavspec render SPEC --out file.png|.gif``: draw one episode of a spec.

The scenario is chosen as ``uavspec evaluate`` chooses it: the spec, its ``--stage`` or an
evaluation ``--scenario`` (its layouts and the run's evaluation seed), ``--set`` last. The
episode is ``--episode K`` of the batch evaluate steps (``--num-envs``, evaluate's default),
so with the same checkpoint and options the drawn episode is the one evaluate scored.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from uavspec.commands._options import add_set_argument
from uavspec.commands._scenario import add_scenario_arguments
from uavspec.errors import UavspecError

if TYPE_CHECKING:  # the CLI imports every command module: keep its start light
    from uavspec.sim.types import Frame
    from uavspec.study.replay import EpisodeRun

_EPILOG = """\
uavspec render study.yaml --scenario shifted --policy runs/x/best.pt --episode 7 --out e7.gif
draws episode 7 of `uavspec evaluate runs/x/best.pt study.yaml --scenario shifted`;
uavspec render study.yaml --stage narrow --set scenario.obstacles.count=9 --out narrow.png"""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "render",
        help="draw an episode (random or checkpoint policy) to PNG/GIF",
        description="Draw one episode of SPEC (a top and a side view per frame) to a PNG "
        "(last frame) or a GIF. The scenario and episode are those `uavspec evaluate` "
        "runs with the same options; --set values apply last.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", help="spec YAML file")
    p.add_argument("--out", required=True, help="output .png (last frame) or .gif (animation)")
    add_scenario_arguments(p)
    add_set_argument(p)
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        help="env seed (default: the spec's seed; with --scenario the run's evaluation seed)",
    )
    p.add_argument(
        "--policy",
        default=None,
        help="checkpoint to act with (default: uniform random actions, seeded by --seed or 0)",
    )
    p.add_argument(
        "--episode", type=int, default=0, help="which episode of the evaluation (default 0)"
    )
    p.add_argument(
        "--num-envs",
        type=int,
        default=None,
        help="envs stepped at once, as evaluate's option (default: evaluate's: 100, or the "
        "scenario's)",
    )
    p.add_argument("--max-frames", type=int, default=200, help="frames to draw at most")
    p.set_defaults(func=run)


def _episode_run(args: argparse.Namespace) -> tuple[EpisodeRun, bool, str]:
    """(EpisodeRun, deterministic, label) of the chosen scenario and episode."""
    from uavspec.commands._options import parse_overrides
    from uavspec.commands._scenario import evaluation_scenario, evaluation_seed, stage_spec
    from uavspec.study.replay import EpisodeRun, episode_run

    overrides = parse_overrides(args.overrides)
    if args.scenario is None:
        spec = stage_spec(args.spec, args.stage, overrides)
        seed = spec.seed if args.seed is None else args.seed
        run = EpisodeRun(spec, seed, args.num_envs or 100, args.episode)
        return run, True, spec.name if args.stage is None else f"{spec.name}:{args.stage}"
    if args.stage is not None:
        raise UavspecError("give --stage or --scenario, not both (a scenario names its spec)")
    from uavspec.study.final import scenario_envs

    plan, scenario = evaluation_scenario(args.spec, args.scenario, overrides, quick=args.quick)
    seed = evaluation_seed(plan) if args.seed is None else args.seed
    num_envs = args.num_envs or scenario_envs(plan.evaluation, scenario)
    try:
        run = episode_run(scenario, seed=seed, num_envs=num_envs, episode=args.episode)
    except ValueError as error:
        raise UavspecError(f"--episode: {error}") from None
    return run, plan.evaluation.deterministic, scenario.name


def run(args: argparse.Namespace) -> int:
    from uavspec.commands.evaluate import check_compatible
    from uavspec.envs.factory import make_vec_env
    from uavspec.envs.render import render_scene, save_animation
    from uavspec.study.replay import replay_episode

    out = Path(args.out)
    if out.suffix.lower() not in (".png", ".gif"):
        raise UavspecError(f"--out must end in .png or .gif, but got {out.name!r}")
    for name in ("episode", "max_frames"):
        if getattr(args, name) < 0:
            flag = "--" + name.replace("_", "-")
            raise UavspecError(f"{flag} must be >= 0, but got {flag}={getattr(args, name)}")
    if args.num_envs is not None and args.num_envs < 1:
        raise UavspecError(f"--num-envs must be >= 1, but got --num-envs={args.num_envs}")
    episode, deterministic, label = _episode_run(args)
    env = make_vec_env(episode.spec, episode.num_envs, seed=episode.seed)
    sim = env.sim
    if args.policy:
        from uavspec.algos import load_policy

        policy = load_policy(Path(args.policy), seed=episode.seed)
        check_compatible(
            (policy.observation_size, policy.action_size),
            (sim.observation_size, sim.action_size),
            policy.metadata.get("observation_layout"),
            env.observation_layout,
        )

        def act(obs: np.ndarray) -> np.ndarray:
            return policy.act(obs, deterministic=deterministic)
    else:
        rng = np.random.default_rng(0 if args.seed is None else args.seed)  # as before

        def act(obs: np.ndarray) -> np.ndarray:
            return rng.uniform(-1, 1, (len(obs), sim.action_size)).astype(np.float32)

    def draw(frame: Frame, index: int, trail: np.ndarray) -> np.ndarray:
        return render_scene(sim.scene, frame, env_index=index, trail=trail)

    replay = replay_episode(env, act, episode.episode, draw, max_frames=args.max_frames)
    env.close()
    save_animation(replay.images if out.suffix.lower() == ".gif" else replay.images[-1:], out)
    print(
        f"wrote {out} ({len(replay.images)} frames of episode {args.episode} of {label}, "
        f"outcome: {replay.outcome})"
    )
    return 0
