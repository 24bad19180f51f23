"""The final test of a game: a game checkpoint's roles (and its fixed policies) over the
games of one evaluation scenario, with win, tie and outcome counts and their intervals.

The record keeps the one-agent schema's headline fields, read for the *primary* team (the
team of the first learning role): ``successes`` / ``success_rate`` / ``success_interval``
are its wins. ``wins`` holds every team's (count, rate, Wilson interval), ``ties`` the
ties', ``outcomes`` the count of each game outcome, ``returns_by_role`` each role's mean
episode return (over its agents and games), ``returns_by_team`` each team's return per game
(summed over its agents, as papers of cooperative teams report it): its mean, standard
deviation and every game's value, in the order the games were played; and, where some
agent's reward is scalarised (objectives), ``objectives_by_agent``: agent -> objective ->
``mean`` and ``std`` over the games of the objective's sum per game (before the
scalarisation's weights: Källström & Heintz 2020's Table III).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from statistics import fmean
from typing import Any

import numpy as np

from uavspec.algos.common.checkpoint import load_checkpoint
from uavspec.algos.independent.checkpoint import game_members
from uavspec.algos.independent.games import TIE, play_evaluation
from uavspec.envs.game import teams_of
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.spec.models import Spec
from uavspec.study.evaluate import wilson_interval
from uavspec.study.plan import PlannedScenario


def is_game_checkpoint(path: Path) -> bool:
    """Whether ``path`` holds the roles of a game (not one agent's policy)."""
    return "roles" in load_checkpoint(Path(path))


def primary_team(path: Path, spec: Spec) -> str:
    """The team of the checkpoint's first learning role in the games of ``spec``."""
    payload = load_checkpoint(Path(path))
    first = next(iter(payload["roles"]))
    return teams_of(spec)[payload["agents"][first][0]]


def count_record(winners: list[str], outcomes: list[str], teams: list[str]) -> dict[str, Any]:
    """``wins`` (team -> count, rate, interval), ``ties`` and ``outcomes`` of finished games."""
    n = len(winners)

    def share(count: int) -> dict[str, Any]:
        return {"count": count, "rate": count / n, "interval": list(wilson_interval(count, n))}

    return {
        "games": n,
        "wins": {t: share(sum(w == t for w in winners)) for t in teams},
        "ties": share(sum(w == TIE for w in winners)),
        "outcomes": {o: outcomes.count(o) for o in sorted(set(outcomes))},
    }


def evaluate_games(
    spec: Spec,
    members_of: Callable[[GameVectorEnv, int], list[Any]],
    *,
    episodes: int,
    seed: int,
    num_envs: int,
    primary: str | None = None,
    deterministic: bool = True,
) -> dict[str, Any]:
    """``episodes`` games of ``spec``, ``num_envs`` at a time (batch ``b`` seeded ``seed + b``),
    played by ``members_of(env, seed + b)`` (each acting for its agents deterministically, or
    sampling from policies seeded with the batch's seed: games from a fixed start then differ
    from batch to batch). The record of the module docstring; ``primary``: the team whose wins
    are ``successes`` (default: the first member's)."""
    winners: list[str] = []
    outcomes: list[str] = []
    returns: dict[str, list[float]] = {}
    team_returns: dict[str, list[float]] = {}
    objectives: dict[str, dict[str, list[float]]] = {}
    lengths: list[float] = []
    left, batch = episodes, 0
    teams: list[str] = []
    while left > 0:
        n = min(num_envs, left)
        env = GameVectorEnv(spec, n, seed=seed + batch)
        teams = sorted(set(env.teams.values()))
        members = members_of(env, seed + batch)
        if primary is None:
            primary = env.teams[members[0].agents[0]]
        played = play_evaluation(env, members, seed=seed + batch, deterministic=deterministic)
        winners += played["winners"]
        outcomes += played["outcomes"]
        lengths += played["lengths"].tolist()
        for member in members:
            values = np.concatenate([played["returns"][a] for a in member.agents])
            returns.setdefault(member.name, []).extend(values.tolist())
        for team in teams:
            summed = sum(
                (played["returns"][a] for a in env.agents if env.teams[a] == team),
                start=np.zeros(n),
            )
            team_returns.setdefault(team, []).extend(summed.tolist())
        for agent, sums in played["objectives"].items():
            for name, value in sums.items():
                objectives.setdefault(agent, {}).setdefault(name, []).extend(value.tolist())
        left -= n
        batch += 1
    assert primary is not None
    counts = count_record(winners, outcomes, teams)
    wins = counts["wins"][primary]
    scalarised = any(
        spec.agent_rewards(i).scalarisation is not None for i in range(len(spec.scenario.agents))
    )
    by_objective = {
        agent: {
            name: {"mean": fmean(v), "std": float(np.std(v))} for name, v in sorted(sums.items())
        }
        for agent, sums in objectives.items()
    }
    return {
        "seed": seed,
        "deterministic": deterministic,
        "episodes": counts["games"],
        "primary_team": primary,
        "successes": wins["count"],
        "success_rate": wins["rate"],
        "success_interval": wins["interval"],
        "interval_method": "wilson",
        **{k: v for k, v in counts.items() if k != "games"},
        "returns_by_role": {name: fmean(v) for name, v in returns.items()},
        "returns_by_team": {team: return_summary(v) for team, v in team_returns.items()},
        **({"objectives_by_agent": by_objective} if scalarised else {}),
        "mean_return": fmean(next(iter(returns.values()))),
        "mean_length": fmean(lengths),
    }


def return_summary(values: list[float]) -> dict[str, Any]:
    """``mean``, ``std`` (population, as over the games played) and ``games`` (every value,
    rounded to 6 decimals) of per-game returns."""
    array = np.asarray(values, dtype=np.float64)
    return {
        "mean": float(array.mean()),
        "std": float(array.std()),
        "games": [round(float(v), 6) for v in array],
    }


def evaluate_game_scenario(
    checkpoint: Path,
    scenario: PlannedScenario,
    *,
    seed: int,
    num_envs: int,
    device: str = "cpu",
    deterministic: bool = True,
) -> dict[str, Any]:
    """The evaluation dict of a game checkpoint on ``scenario`` (the final test of a game)."""
    record = evaluate_games(
        scenario.spec,
        lambda env, batch_seed: game_members(checkpoint, env, device=device, seed=batch_seed),
        episodes=scenario.episodes,
        seed=seed,
        num_envs=num_envs,
        primary=primary_team(checkpoint, scenario.spec),
        deterministic=deterministic,
    )
    return {"scenario": scenario.description, "set": scenario.set, **record}


__all__ = [
    "count_record",
    "evaluate_game_scenario",
    "evaluate_games",
    "is_game_checkpoint",
    "primary_team",
]
