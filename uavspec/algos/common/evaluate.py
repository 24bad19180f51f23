"""Deterministic evaluation: one episode per env of a separate vector env."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from gymnasium.vector import VectorEnv

from uavspec.algos.common.episodes import summarise


def evaluate_episodes(
    env: VectorEnv,
    act: Callable[[np.ndarray], np.ndarray],
    *,
    seed: int,
    max_steps: int = 1_000_000,
) -> dict[str, float]:
    """Run the first episode of each of the env's N sub-envs (reset with ``seed``) under
    ``act(obs (N, D)) -> env actions (N, A)``; ``eval/*`` means over the N episodes, and
    ``eval/outcomes/<name>`` the fraction of them that ended with each outcome (summing to 1)."""
    obs, _ = env.reset(seed=seed)
    n = obs.shape[0]
    returns = np.zeros(n)
    lengths = np.zeros(n, dtype=np.int64)
    running = np.ones(n, dtype=bool)
    records: list[dict[str, Any]] = [{} for _ in range(n)]
    for _ in range(max_steps):
        obs, rewards, terminated, truncated, infos = env.step(act(obs))
        returns += np.where(running, rewards, 0.0)
        lengths += running
        ended = running & (np.asarray(terminated) | np.asarray(truncated))
        episode, mask = infos.get("episode", {}), infos.get("_episode", np.zeros(n, dtype=bool))
        for i in np.flatnonzero(ended):
            records[i] = {"return": float(returns[i]), "length": int(lengths[i]), "terms": {}}
            if mask[i] and "success" in episode:
                records[i]["success"] = bool(episode["success"][i])
            if mask[i] and "outcome" in episode:
                records[i]["outcome"] = str(episode["outcome"][i])
        running &= ~ended
        if not running.any():
            break
    finished = [r for r in records if r]
    return {k.replace("charts/", "eval/"): v for k, v in summarise(finished).items()}
