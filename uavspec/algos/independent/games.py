"""Game results as metrics: win, tie and outcome rates of finished games, and the
evaluation games every role plays with its current policy."""

from __future__ import annotations

from collections.abc import Sequence
from statistics import fmean
from typing import Any

import numpy as np

from uavspec.envs.multi_vector import GAME, GameVectorEnv
from uavspec.policies.base import GameView

TIE = "tie"


def game_metrics(
    winners: Sequence[str], outcomes: Sequence[str], teams: Sequence[str], prefix: str
) -> dict[str, float]:
    """``<prefix>win_rate/<team>`` for every team, ``<prefix>tie_rate`` and
    ``<prefix>outcomes/<name>`` over the finished games (each a winner and an outcome); {} for
    none. A game with no winner and no tie (every agent crashed alone) counts in neither."""
    n = len(winners)
    if n == 0:
        return {}
    out = {f"{prefix}win_rate/{t}": sum(w == t for w in winners) / n for t in teams}
    out[f"{prefix}tie_rate"] = sum(w == TIE for w in winners) / n
    out[f"{prefix}games"] = float(n)
    for name in sorted(set(outcomes)):
        out[f"{prefix}outcomes/{name}"] = sum(o == name for o in outcomes) / n
    return out


def views(env: GameVectorEnv, agents: Sequence[str]) -> dict[str, GameView]:
    """The game view of each of ``agents`` now (what scripts read)."""
    return {a: env.game.view(a) for a in agents}


def play_evaluation(
    env: GameVectorEnv,
    members: Sequence[Any],
    *,
    seed: int,
    deterministic: bool = True,
    max_steps: int = 1_000_000,
) -> dict[str, Any]:
    """The first game of each of the env's N games (reset with ``seed``), every member acting
    deterministically (or sampling its actions: ``deterministic=False``). Returns ``winners``, ``outcomes`` (N,) lists and ``returns``:
    agent -> (N,) episode returns, ``lengths`` (N,) game lengths and ``objectives``: agent ->
    objective -> (N,) the sum over the game of its reward vector's column (before the
    scalarisation's weights)."""
    obs, _ = env.reset(seed=seed)
    n = env.num_envs
    running = np.ones(n, dtype=bool)
    returns = {a: np.zeros(n) for a in env.agents}
    names = {a: env.game.rewards[a].objective_names for a in env.agents}
    vectors = {a: np.zeros((n, len(names[a]))) for a in env.agents}
    lengths = np.zeros(n, dtype=np.int64)
    winners = np.full(n, "", dtype=object)
    outcomes = np.full(n, "", dtype=object)
    needs_view = [a for m in members if getattr(m, "needs_view", False) for a in m.agents]
    for _ in range(max_steps):
        now = views(env, needs_view) if needs_view else {}
        actions: dict[str, np.ndarray] = {}
        for member in members:
            actions.update(member.evaluate(obs, now, deterministic=deterministic))
        obs, rewards, _, _, infos = env.step(actions)
        for a in env.agents:
            returns[a] += np.where(running, rewards[a], 0.0)
            vectors[a] += np.where(running[:, None], infos[a]["reward_vector"], 0.0)
        lengths += running
        done = running & infos[GAME]["done"]
        winners[done] = infos[GAME]["winner"][done]
        outcomes[done] = infos[GAME]["outcome"][done]
        running &= ~done
        if not running.any():
            break
    return {
        "winners": [str(w) for w in winners],
        "outcomes": [str(o) for o in outcomes],
        "returns": returns,
        "lengths": lengths,
        "objectives": {
            a: {name: vectors[a][:, k] for k, name in enumerate(names[a])} for a in env.agents
        },
    }


def evaluation_metrics(
    played: dict[str, Any],
    members: Sequence[Any],
    teams: Sequence[str],
    primary: str | None = None,
) -> dict[str, float]:
    """``eval/`` game metrics and each role's ``eval/<role>/episodic_return`` (mean over its
    agents and the games) and ``eval/episode_length``; with a ``primary`` team (the first
    learning role's), ``eval/success_rate`` is its win rate (the final test's headline, and
    the default objective of a stage)."""
    out = game_metrics(played["winners"], played["outcomes"], teams, "eval/")
    if primary is not None and f"eval/win_rate/{primary}" in out:
        out["eval/success_rate"] = out[f"eval/win_rate/{primary}"]
    for member in members:
        values = np.concatenate([played["returns"][a] for a in member.agents])
        out[f"eval/{member.name}/episodic_return"] = fmean(values.tolist())
    out["eval/episode_length"] = fmean(played["lengths"].tolist())
    return out


__all__ = ["TIE", "evaluation_metrics", "game_metrics", "play_evaluation", "views"]
