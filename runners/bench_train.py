"""Trainer benchmark: uavspec vs Stable-Baselines3, side by side in one run.

(a) time to solve: training wall-clock until 80 % success over 100 deterministic evaluation
    episodes on the same uavspec env (evaluation time excluded for both), for uavspec PPO with
    its documented defaults, SB3 PPO with its defaults, and SB3 PPO with better settings;
(b) like for like: the same network, hyperparameters (SB3's PPO defaults) and samples: env
    timesteps/s of both and the share of rollout vs update;
(c) SAC on Pendulum-v1, one env, one gradient step per env step, same networks and batch:
    timesteps/s and final return.

Usage: python runners/bench_train.py --out reports/bench/train.md [--quick]
Every number in the report is measured by this script in the run that writes it.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium
import numpy as np
import torch
from gymnasium.vector import AutoresetMode

import uavspec
from uavspec.algos import train
from uavspec.algos.common.evaluate import evaluate_episodes
from uavspec.spec.models import AlgorithmSpec

SPEC = "specs/quickstart.yaml"
EVAL_EPISODES = 100
EVAL_SEED = 12345
SOLVED = 0.8


class EvalClock:
    """Wraps the evaluation vector env and adds up the wall-clock time evaluations take."""

    def __init__(self, env: Any) -> None:
        self.env, self.total, self._start, self._end = env, 0.0, 0.0, 0.0

    def __getattr__(self, name: str) -> Any:
        return getattr(self.env, name)

    def reset(self, **kwargs: Any) -> Any:
        self._start = time.perf_counter()
        return self.env.reset(**kwargs)

    def step(self, action: np.ndarray) -> Any:
        out = self.env.step(action)
        self._end = time.perf_counter()
        return out

    def close_episode_batch(self) -> None:
        self.total += max(self._end - self._start, 0.0)


def solve_uavspec(spec: uavspec.Spec, budget: int, eval_every: int) -> dict[str, Any]:
    algo = AlgorithmSpec.model_validate({"kind": "ppo", "eval_episodes": EVAL_EPISODES})
    clocks: list[EvalClock] = []

    def make(n: int, seed: int) -> Any:
        env = uavspec.make_vec_env(spec, n, seed=seed, autoreset_mode=AutoresetMode.SAME_STEP)
        if n == EVAL_EPISODES and not clocks:
            clocks.append(EvalClock(env))
            return clocks[0]
        return env

    start = time.perf_counter()
    found: dict[str, Any] = {}

    def on_eval(step: int, metrics: dict[str, float]) -> bool:
        clocks[0].close_episode_batch()
        rate = metrics.get("eval/success_rate", 0.0)
        if rate >= SOLVED:
            found.update(step=step, rate=rate)
            found["seconds"] = time.perf_counter() - start - clocks[0].total
            return False
        return True

    out = Path("runs/bench_train/uavspec_ppo")
    train(
        algo,
        make,
        seed=0,
        logdir=out,
        total_timesteps=budget,
        eval_every=eval_every,
        on_eval=on_eval,
    )
    found.setdefault("seconds", None)
    found["wall_s"] = time.perf_counter() - start - (clocks[0].total if clocks else 0.0)
    return found


def _sb3_eval_env(spec: uavspec.Spec) -> Any:
    return uavspec.make_vec_env(spec, EVAL_EPISODES, seed=EVAL_SEED + 1)


def solve_sb3(
    spec: uavspec.Spec, budget: int, eval_every: int, **ppo_kwargs: Any
) -> dict[str, Any]:
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env as sb3_vec

    n_envs = int(ppo_kwargs.pop("n_envs", 1))
    env = sb3_vec(lambda: uavspec.make_env(spec), n_envs=n_envs, seed=0)
    model = PPO("MlpPolicy", env, seed=0, device="cpu", verbose=0, **ppo_kwargs)
    eval_env = _sb3_eval_env(spec)
    state = {"eval_s": 0.0, "next": eval_every}
    found: dict[str, Any] = {}
    start = time.perf_counter()

    class Solve(BaseCallback):  # type: ignore[misc]
        def _on_step(self) -> bool:
            if self.num_timesteps < state["next"]:
                return True
            state["next"] += eval_every
            t0 = time.perf_counter()
            metrics = evaluate_episodes(
                eval_env, lambda o: model.predict(o, deterministic=True)[0], seed=EVAL_SEED
            )
            state["eval_s"] += time.perf_counter() - t0
            if metrics.get("eval/success_rate", 0.0) >= SOLVED:
                found.update(step=self.num_timesteps, rate=metrics["eval/success_rate"])
                found["seconds"] = time.perf_counter() - start - state["eval_s"]
                return False
            return True

    model.learn(total_timesteps=budget, callback=Solve())
    found.setdefault("seconds", None)
    found["wall_s"] = time.perf_counter() - start - state["eval_s"]
    return found


def like_for_like(spec: uavspec.Spec, iterations: int) -> dict[str, dict[str, float]]:
    """SB3 PPO defaults on both: 1 env, n_steps 2048, batch 64, 10 epochs, [64, 64] tanh."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    samples = 2048 * iterations
    algo = AlgorithmSpec.model_validate(
        {
            "kind": "ppo",
            "num_envs": 1,
            "num_steps": 2048,
            "num_minibatches": 32,
            "update_epochs": 10,
            "learning_rate": 3e-4,
            "normalize_obs": False,
            "normalize_reward": False,
            "anneal_lr": False,
            "clip_vloss": False,
            "actor": {"hidden": [64, 64], "activation": "tanh"},
            "critic": {"hidden": [64, 64], "activation": "tanh"},
        }
    )

    def make(n: int, seed: int) -> Any:
        return uavspec.make_vec_env(spec, n, seed=seed, autoreset_mode=AutoresetMode.SAME_STEP)

    t0 = time.perf_counter()
    result = train(
        algo, make, seed=0, logdir=Path("runs/bench_train/like_uavspec"), total_timesteps=samples
    )
    ours_total = time.perf_counter() - t0
    rollout = update = 0.0
    import json

    assert result.perf is not None
    for line in result.perf.read_text().splitlines():
        row = json.loads(line)
        rollout += row.get("perf/rollout_s", 0.0)
        update += row.get("perf/update_s", 0.0)

    times = {"rollout": 0.0, "start": 0.0}

    class Clock(BaseCallback):  # type: ignore[misc]
        def _on_rollout_start(self) -> None:
            times["start"] = time.perf_counter()

        def _on_rollout_end(self) -> None:
            times["rollout"] += time.perf_counter() - times["start"]

        def _on_step(self) -> bool:
            return True

    model = PPO("MlpPolicy", uavspec.make_env(spec), seed=0, device="cpu", verbose=0)
    t0 = time.perf_counter()
    model.learn(total_timesteps=samples, callback=Clock())
    sb3_total = time.perf_counter() - t0
    return {
        "uavspec": {
            "sps": samples / ours_total,
            "rollout": rollout,
            "update": update,
            "total": ours_total,
        },
        "sb3": {
            "sps": samples / sb3_total,
            "rollout": times["rollout"],
            "update": sb3_total - times["rollout"],
            "total": sb3_total,
        },
    }


def sac_pendulum(steps: int) -> dict[str, dict[str, float]]:
    from stable_baselines3 import SAC

    def final_return(act: Callable[[np.ndarray], np.ndarray]) -> float:
        env = gymnasium.make_vec("Pendulum-v1", num_envs=10, vectorization_mode="sync")
        return float(evaluate_episodes(env, act, seed=7)["eval/episodic_return"])

    common = {"batch_size": 256, "buffer_size": 100_000, "learning_starts": 1000}
    algo = AlgorithmSpec.model_validate(
        {
            "kind": "sac",
            "num_envs": 1,
            "gradient_steps": 1,
            "train_freq": 1,
            "actor": {"hidden": [256, 256], "activation": "relu"},
            "critic": {"hidden": [256, 256], "activation": "relu"},
            **common,
        }
    )

    def make(n: int, seed: int) -> Any:
        env = gymnasium.make_vec(
            "Pendulum-v1",
            num_envs=n,
            vectorization_mode="sync",
            vector_kwargs={"autoreset_mode": AutoresetMode.SAME_STEP},
        )
        return gymnasium.wrappers.vector.RecordEpisodeStatistics(env)

    t0 = time.perf_counter()
    result = train(
        algo, make, seed=0, logdir=Path("runs/bench_train/sac_uavspec"), total_timesteps=steps
    )
    ours_s = time.perf_counter() - t0
    policy = uavspec.algos.load_policy(result.checkpoint)
    ours_ret = final_return(lambda o: policy.act(o, deterministic=True))

    model = SAC(
        "MlpPolicy",
        "Pendulum-v1",
        seed=0,
        device="cpu",
        verbose=0,
        train_freq=1,
        gradient_steps=1,
        policy_kwargs={"net_arch": [256, 256]},
        **common,
    )
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps)
    sb3_s = time.perf_counter() - t0
    sb3_ret = final_return(lambda o: model.predict(o, deterministic=True)[0])
    return {
        "uavspec": {"sps": steps / ours_s, "final_return": ours_ret},
        "sb3": {"sps": steps / sb3_s, "final_return": sb3_ret},
    }


def _fmt_solve(r: dict[str, Any]) -> tuple[str, str]:
    if r.get("seconds") is None:
        return "not within budget", f"> {r['wall_s']:.1f} s"
    return f"{r['step']:,}", f"{r['seconds']:.1f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="reports/bench/train.md")
    parser.add_argument("--quick", action="store_true", help="smaller budgets (smoke test)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    spec = uavspec.load_spec(SPEC)
    budget, sb3_budget = (60_000, 20_000) if args.quick else (300_000, 300_000)
    eval_every = 10_240

    print("(a) time to solve ...", flush=True)
    ours = solve_uavspec(spec, budget, eval_every)
    print("    uavspec", ours, flush=True)
    sb3_default = solve_sb3(spec, sb3_budget, eval_every)
    print("    sb3 defaults", sb3_default, flush=True)
    better = {"n_envs": 8, "n_steps": 256, "batch_size": 512, "n_epochs": 4}
    sb3_better = solve_sb3(spec, sb3_budget, eval_every, **better)
    print("    sb3 better", sb3_better, flush=True)
    print("(b) like for like ...", flush=True)
    like = like_for_like(spec, 1 if args.quick else 3)
    print("   ", like, flush=True)
    print("(c) SAC on Pendulum-v1 ...", flush=True)
    sac = sac_pendulum(2000 if args.quick else 8000)
    print("   ", sac, flush=True)

    lines = [
        "# Trainer benchmark: uavspec vs Stable-Baselines3",
        "",
        f"Written by `python runners/bench_train.py{' --quick' if args.quick else ''}` on "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, torch {torch.__version__} (1 thread), "
        f"{time.strftime('%Y-%m-%d')}. Every number below was measured in that one run; the "
        "machine is shared and noisy, so read the ratios.",
        "",
        f"## (a) Time to solve `{SPEC}` (80 % success over {EVAL_EPISODES} deterministic episodes)",
        "",
        f"Evaluation every {eval_every:,} env steps with the same evaluator for both; evaluation "
        "time is excluded. Training seed 0.",
        "",
        "| trainer | settings | steps to 80 % | training wall-clock |",
        "|---|---|---|---|",
    ]
    rows = [
        ("uavspec PPO", "documented defaults (32 envs x 64 steps, 4 minibatches, 4 epochs)", ours),
        ("SB3 PPO", "defaults (1 env, n_steps 2048, batch 64, 10 epochs)", sb3_default),
        ("SB3 PPO", "8 envs, n_steps 256, batch 512, 4 epochs", sb3_better),
    ]
    for name, settings, r in rows:
        steps, secs = _fmt_solve(r)
        lines.append(f"| {name} | {settings} | {steps} | {secs} |")
    if ours.get("seconds"):
        for label, r in (("SB3 defaults", sb3_default), ("SB3 better settings", sb3_better)):
            other = r["seconds"] if r.get("seconds") else r["wall_s"]
            bound = "" if r.get("seconds") else "at least "
            lines.append("")
            lines.append(
                f"uavspec PPO solves {bound}{other / ours['seconds']:.1f}x faster than {label}."
            )
    u, s = like["uavspec"], like["sb3"]
    lines += [
        "",
        "## (b) Like for like: SB3's PPO defaults on both",
        "",
        "1 env, 2,048 steps per rollout, 32 minibatches of 64, 10 epochs, lr 3e-4, separate "
        "[64, 64] tanh actor and critic, no normalisation; the same number of samples.",
        "",
        "| trainer | timesteps/s | rollout | update | total |",
        "|---|---|---|---|---|",
    ]
    for name, r in (("uavspec", u), ("SB3", s)):
        lines.append(
            f"| {name} | {r['sps']:,.0f} | {r['rollout']:.1f} s ({r['rollout'] / r['total']:.0%}) "
            f"| {r['update']:.1f} s ({r['update'] / r['total']:.0%}) | {r['total']:.1f} s |"
        )
    lines += [
        "",
        f"uavspec runs these settings {u['sps'] / s['sps']:.1f}x as fast as SB3. Measured "
        f"shares of the update: uavspec {u['update'] / u['total']:.0%}, SB3 "
        f"{s['update'] / s['total']:.0%} ({'the update dominates' if u['update'] > u['rollout'] else 'the single-env rollout dominates'} "
        "uavspec's time at these settings). SB3's defaults spend 320 gradient steps of 64 "
        "samples on every 2,048 env steps; uavspec's documented defaults collect from 32 batched "
        "envs and update with 4 epochs of 4 minibatches of 512 (16 gradient steps per 2,048 "
        "samples), so both the per-step env cost and the update cost per sample drop; (a) "
        "shows what that buys in time to solve.",
        "",
        "## (c) SAC on Pendulum-v1 (1 env, 1 gradient step per env step, [256, 256], batch 256)",
        "",
        "| trainer | timesteps/s | final return (10 episodes) |",
        "|---|---|---|",
    ]
    for name, r in (("uavspec SAC", sac["uavspec"]), ("SB3 SAC", sac["sb3"])):
        lines.append(f"| {name} | {r['sps']:,.0f} | {r['final_return']:.0f} |")
    lines += [
        "",
        f"{2000 if args.quick else 8000:,} env steps each; uavspec SAC runs "
        f"{sac['uavspec']['sps'] / sac['sb3']['sps']:.2f}x SB3's rate.",
        "",
    ]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text("\n".join(lines))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
