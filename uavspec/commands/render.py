"""``uavspec render SPEC --out file.png|.gif``: draw one episode of a spec."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from uavspec.errors import UavspecError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("render", help="draw an episode (random or checkpoint policy) to PNG/GIF")
    p.add_argument("spec", help="spec YAML file")
    p.add_argument("--out", required=True, help="output .png (last frame) or .gif (animation)")
    p.add_argument("--stage", default=None, help="curriculum stage name or index")
    p.add_argument("--seed", type=int, default=None, help="episode seed (default: spec seed)")
    p.add_argument("--policy", default=None, help="checkpoint to act with (default: random)")
    p.add_argument("--max-frames", type=int, default=200, help="frames to draw at most")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from uavspec.envs.factory import make_env
    from uavspec.envs.render import save_animation

    out = Path(args.out)
    if out.suffix.lower() not in (".png", ".gif"):
        raise UavspecError(f"--out must end in .png or .gif, but got {out.name!r}")
    env = make_env(args.spec, stage=args.stage, seed=args.seed, render_mode="rgb_array")
    policy = None
    if args.policy:
        from uavspec.algos import load_policy

        policy = load_policy(Path(args.policy))
    rng = np.random.default_rng(0 if args.seed is None else args.seed)
    obs, info = env.reset(seed=args.seed)
    frames = [env.render()]
    outcome = "running"
    for _ in range(args.max_frames):
        if policy is None:
            action = rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
        else:
            action = policy.act(obs[None, :], deterministic=True)[0]
        obs, _, terminated, truncated, info = env.step(action)
        frames.append(env.render())
        outcome = info["outcome"]
        if terminated or truncated:
            break
    images = [f for f in frames if f is not None]
    if out.suffix.lower() == ".gif":
        save_animation(images, out)
    else:
        save_animation(images[-1:], out)
    print(f"wrote {out} ({len(images)} frames, outcome: {outcome})")
    return 0
