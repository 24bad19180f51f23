"""Trainer benchmark: uavspec PPO vs Stable-Baselines3 PPO set up as rl-zoo3 sets it up.

Both train on ``specs/quickstart.yaml`` with the same settings (uavspec's documented PPO
defaults; SB3 through ``VecNormalize`` and a batched ``VecEnv``, with rollout, minibatch,
epochs, learning-rate schedule, discount, GAE, clip, entropy, network and initial log std
matched), over several seeds. At every checkpoint, after the same update, both policies are
scored on the same deterministic evaluation episodes, giving success against env steps and
against training seconds, with intervals over seeds, and the wall-clock ratio to reach the
success threshold.

Usage:
    python runners/bench_train.py [--seeds 5] [--timesteps 204800] [--eval-every 10240]
        [--eval-episodes 100] [--sb3-env batched|dummy]      # trains, writes JSON, md, plots
    python runners/bench_train.py --render-only              # md and plots from the JSON
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import torch
from gymnasium.vector import AutoresetMode

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_train_report as report
import bench_train_sb3 as sb3

import uavspec
from uavspec.algos.common.evaluate import evaluate_episodes
from uavspec.algos.ppo.config import PPOConfig
from uavspec.algos.ppo.trainer import Trainer

SPEC = "specs/quickstart.yaml"
EVAL_SEED = 12345
THRESHOLD = 0.8
RUN_DIR = Path("runs/bench_train")
FULL_BUDGET = {"seeds": 5, "timesteps": 204_800, "eval_every": 10_240, "eval_episodes": 100}
"""The defaults: the benchmark's result; smaller budgets are smoke tests (the report says so)."""

# --- the two configurations ------------------------------------------------------------------


def ours_config(total_timesteps: int) -> PPOConfig:
    """uavspec's documented PPO defaults (``PPOConfig()``), with the benchmark's budget."""
    return PPOConfig(total_timesteps=total_timesteps)


# --- one training run per framework ----------------------------------------------------------


class EvalTimer:
    """Scores a policy on the fixed evaluation episodes and adds up the time that takes."""

    def __init__(self, env: Any) -> None:
        self.env, self.seconds = env, 0.0

    def __call__(self, act: Callable[[np.ndarray], np.ndarray]) -> dict[str, float]:
        t0 = time.perf_counter()
        metrics = evaluate_episodes(self.env, act, seed=EVAL_SEED)
        self.seconds += time.perf_counter() - t0
        return {
            "success": float(metrics.get("eval/success_rate", 0.0)),
            "return": float(metrics["eval/episodic_return"]),
        }


def run_uavspec(
    c: PPOConfig, spec: uavspec.Spec, seed: int, eval_every: int, evaluate: EvalTimer
) -> dict[str, Any]:
    """Train uavspec PPO (``Trainer``, as ``uavspec.algos.train`` runs it) and score every
    checkpoint through ``on_eval``, which runs right after the iteration's update."""
    checkpoints: list[dict[str, float]] = []
    holder: list[Trainer] = []

    def make(n: int, env_seed: int) -> Any:
        return uavspec.make_vec_env(spec, n, seed=env_seed, autoreset_mode=AutoresetMode.SAME_STEP)

    def on_eval(step: int, _metrics: dict[str, float]) -> bool:
        seconds = time.perf_counter() - start - evaluate.seconds
        done = holder[0].iteration_index  # rollout + update iterations finished
        point = {"step": step, "iterations": done, "seconds": seconds}
        checkpoints.append(point | evaluate(holder[0].env_action))
        return True

    trainer = Trainer(
        c,
        make,
        seed=seed,
        logdir=RUN_DIR / "uavspec" / f"seed-{seed}",
        total_timesteps=c.total_timesteps,
        device="cpu",
        eval_every=eval_every,
        on_eval=on_eval,
        progress=False,
    )
    holder.append(trainer)
    evaluate.seconds = 0.0
    start = time.perf_counter()
    try:
        trainer.train()
    finally:
        trainer.close()
    seconds = time.perf_counter() - start - evaluate.seconds
    return run_record(seed, checkpoints, seconds, trainer.global_step)


def run_sb3(
    hyper: dict[str, Any],
    make_venv: Callable[[uavspec.Spec, int, int], Any],
    spec: uavspec.Spec,
    seed: int,
    eval_every: int,
    evaluate: EvalTimer,
) -> dict[str, Any]:
    """Train SB3 PPO and score a checkpoint at the start of the first rollout at or past
    each multiple of ``eval_every`` (after the update of the rollout that got there), and
    once after ``learn`` returns."""
    from stable_baselines3.common.callbacks import BaseCallback

    model, norm = sb3.build_sb3(hyper, make_venv(spec, hyper["n_envs"], seed), seed)
    checkpoints: list[dict[str, float]] = []
    state = {"next": eval_every}

    act = sb3.sb3_act(model, norm)

    def checkpoint() -> None:
        step = model.num_timesteps
        if step < state["next"]:
            return
        while state["next"] <= step:
            state["next"] += eval_every
        seconds = time.perf_counter() - start - evaluate.seconds
        done = model._n_updates // model.n_epochs  # SB3 counts one update per epoch
        point = {"step": step, "iterations": done, "seconds": seconds}
        checkpoints.append(point | evaluate(act))

    class Checkpoints(BaseCallback):
        def _on_rollout_start(self) -> None:
            checkpoint()

        def _on_step(self) -> bool:
            return True

    evaluate.seconds = 0.0
    start = time.perf_counter()
    model.learn(total_timesteps=hyper["n_timesteps"], callback=Checkpoints())
    checkpoint()
    seconds = time.perf_counter() - start - evaluate.seconds
    norm.close()
    return run_record(seed, checkpoints, seconds, int(model.num_timesteps))


def run_record(
    seed: int, checkpoints: list[dict[str, float]], seconds: float, steps: int
) -> dict[str, Any]:
    """One seed's result: its checkpoints, training seconds (evaluation excluded) and rate."""
    return {
        "seed": seed,
        "checkpoints": checkpoints,
        "env_steps": steps,
        "train_seconds": seconds,
        "steps_per_second": steps / max(seconds, 1e-9),
    }


# --- the whole benchmark ---------------------------------------------------------------------


def machine_facts() -> dict[str, Any]:
    """CPU, core counts, thread settings and versions of the machine that runs the benchmark."""
    import stable_baselines3

    cpu = platform.processor() or platform.machine()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        names = [
            ln.split(":", 1)[1].strip()
            for ln in cpuinfo.read_text().splitlines()
            if ln.startswith("model name")
        ]
        cpu = names[0] if names else cpu
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
        "python": platform.python_version(),
        "torch": torch.__version__,
        "sb3": stable_baselines3.__version__,
        "load_average_1min": round(os.getloadavg()[0], 2) if hasattr(os, "getloadavg") else None,
    }


def git_commit() -> str:
    """``git rev-parse --short HEAD``, with ``+dirty`` when tracked files differ from it."""

    def git(*args: str) -> str:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=False).stdout

    commit = git("rev-parse", "--short", "HEAD").strip() or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no").strip()
    return commit + ("+dirty" if dirty else "")


def run_benchmark(args: argparse.Namespace, command: str) -> dict[str, Any]:
    """Train both frameworks for every seed (back to back per seed); the results object."""
    torch.set_num_threads(1)
    spec = uavspec.load_spec(SPEC)
    c = ours_config(args.timesteps)
    hyper = sb3.sb3_hyperparams(c)
    make_venv, env_note = sb3.SB3_ENVS[args.sb3_env]
    eval_env = uavspec.make_vec_env(
        spec, args.eval_episodes, seed=EVAL_SEED, autoreset_mode=AutoresetMode.SAME_STEP
    )
    evaluate = EvalTimer(eval_env)
    runs: dict[str, list[dict[str, Any]]] = {"uavspec": [], "sb3": []}
    machine = machine_facts()
    started = time.perf_counter()
    # Warm-up, discarded: one iteration of each, so first-call costs (imports, kernels, the
    # simulator's compiled paths) land in neither framework's first timed seed.
    warm = ours_config(c.batch_size)
    run_uavspec(warm, spec, 0, c.batch_size, evaluate)
    run_sb3(sb3.sb3_hyperparams(warm), make_venv, spec, 0, c.batch_size, evaluate)
    for seed in range(args.seeds):
        runs["uavspec"].append(run_uavspec(c, spec, seed, args.eval_every, evaluate))
        runs["sb3"].append(run_sb3(hyper, make_venv, spec, seed, args.eval_every, evaluate))
        for name in report.FRAMEWORKS:
            r = runs[name][-1]
            last = r["checkpoints"][-1] if r["checkpoints"] else {}
            print(
                f"seed {seed} {name:8s} {r['train_seconds']:7.1f} s  "
                f"{r['steps_per_second']:8,.0f} steps/s  final success {last.get('success')}",
                flush=True,
            )
    eval_env.close()
    return {
        "meta": {
            "command": command,
            "render_command": f"python runners/bench_train.py --render-only --json {args.json}",
            "json": Path(args.json).name,
            "commit": git_commit(),
            "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "machine": machine,
            "load_average_1min_end": machine_facts()["load_average_1min"],
            "total_wall_seconds": time.perf_counter() - started,
            "full_budget_options": FULL_BUDGET,
            "full_budget": all(getattr(args, k) == v for k, v in FULL_BUDGET.items()),
        },
        "budget": {
            "spec": SPEC,
            "seeds": list(range(args.seeds)),
            "timesteps": args.timesteps,
            "eval_every": args.eval_every,
            "eval_episodes": args.eval_episodes,
            "eval_seed": EVAL_SEED,
            "threshold": args.threshold,
        },
        "configs": {
            "uavspec": c.model_dump(mode="json"),
            "sb3": hyper,
            "sb3_env": f"`{args.sb3_env}`: {env_note}",
            "matched": [list(row) for row in sb3.matched_rows(c, hyper)],
            "differences": sb3.DIFFERENCES,
        },
        "runs": runs,
    }


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    doc = (__doc__ or "").splitlines()[0]
    parser = argparse.ArgumentParser(description=doc)
    full = FULL_BUDGET
    parser.add_argument("--seeds", type=int, default=full["seeds"], help="training seeds 0..N-1")
    parser.add_argument("--timesteps", type=int, default=full["timesteps"], help="steps per run")
    parser.add_argument(
        "--eval-every", type=int, default=full["eval_every"], help="env steps between checkpoints"
    )
    parser.add_argument(
        "--eval-episodes", type=int, default=full["eval_episodes"], help="episodes per checkpoint"
    )
    parser.add_argument("--threshold", type=float, default=THRESHOLD, help="success to reach")
    parser.add_argument("--sb3-env", choices=sorted(sb3.SB3_ENVS), default="batched")
    parser.add_argument("--out", default="reports/bench/train.md", help="the Markdown report")
    parser.add_argument("--json", default="reports/bench/train.json", help="the results file")
    parser.add_argument("--plots", default="reports/bench/plots", help="folder of the PNG plots")
    parser.add_argument(
        "--render-only", action="store_true", help="rebuild the report from --json only"
    )
    return parser.parse_args(argv)


def check_budget(args: argparse.Namespace) -> str | None:
    """A message naming the bad option, or None when the budgets fit together."""
    batch = ours_config(args.timesteps).batch_size
    if args.seeds < 2:
        return f"--seeds must be >= 2 for intervals, but got --seeds={args.seeds}"
    if args.eval_every <= 0 or args.eval_every % batch:
        return (
            f"--eval-every must be a positive multiple of the batch ({batch} env steps), so that "
            f"both frameworks are scored after the same update, but got {args.eval_every}"
        )
    if args.timesteps < args.eval_every:
        return f"--timesteps must be >= --eval-every, but got {args.timesteps} < {args.eval_every}"
    if args.eval_episodes < 1 or not 0 < args.threshold <= 1:
        return "--eval-episodes must be >= 1 and --threshold in (0, 1]"
    return None


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    json_path, md_path = Path(args.json), Path(args.out)
    if args.render_only:
        if not json_path.exists():
            print(f"{json_path}: no such results file (run without --render-only first)")
            sys.exit(2)
    else:
        problem = check_budget(args)
        if problem is not None:
            print(f"bench_train: {problem}")
            sys.exit(2)
        options = {
            "seeds": args.seeds,
            "timesteps": args.timesteps,
            "eval-every": args.eval_every,
            "eval-episodes": args.eval_episodes,
            "threshold": args.threshold,
            "sb3-env": args.sb3_env,
        }
        command = "python runners/bench_train.py " + " ".join(
            f"--{k} {v}" for k, v in options.items()
        )
        results = run_benchmark(args, command)
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(json.dumps(results, indent=1) + "\n")
    report.write_report(json_path, md_path, Path(args.plots))
    print(f"wrote {md_path} from {json_path}")


if __name__ == "__main__":
    main()
