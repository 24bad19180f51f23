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
