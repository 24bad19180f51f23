"""Tiny, fast configs of every algorithm for the plumbing tests (not for learning)."""

from __future__ import annotations

from typing import Any

SMALL_NET = {"hidden": [16, 16], "activation": "tanh"}

ONE_AGENT_KINDS = ["ddpg", "ppo", "reinforce", "sac"]
"""The algorithms that train one agent on a vector env (``independent`` plays games: its
tests are ``test_independent.py``)."""

FAST: dict[str, dict[str, Any]] = {
    "ppo": {"num_envs": 2, "num_steps": 64, "num_minibatches": 4, "update_epochs": 2},
    "reinforce": {"num_envs": 4, "max_steps": 50, "std_schedule": "linear"},
    "sac": {"learning_starts": 100, "batch_size": 32, "log_every": 100},
    "ddpg": {"learning_starts": 100, "batch_size": 32, "log_every": 100},
}


def fast_config(kind: str, **overrides: Any) -> dict[str, Any]:
    """``{"kind": kind, ...}`` for ``AlgorithmSpec``; 512 steps by default."""
    return {
        "kind": kind,
        "total_timesteps": 512,
        "actor": SMALL_NET,
        "critic": SMALL_NET,
        **FAST[kind],
        **overrides,
    }


def fast_trainer(kind: str, make_env: Any, logdir: Any, **overrides: Any) -> Any:
    """The trainer of ``fast_config(kind, **overrides)`` on ``make_env`` (seed 3, CPU, no
    evaluations), before training: what the checkpoint and loss tests step by hand."""
    import importlib

    from uavspec.algos import algorithm_config
    from uavspec.spec.models import AlgorithmSpec

    config = algorithm_config(AlgorithmSpec.model_validate(fast_config(kind, **overrides)))
    module = importlib.import_module(f"uavspec.algos.{kind}.trainer")
    return module.Trainer(
        config, make_env, seed=3, logdir=logdir, total_timesteps=None, device="cpu",
        eval_every=None, on_eval=None, progress=False,
    )  # fmt: skip
