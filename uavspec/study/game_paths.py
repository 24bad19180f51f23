"""Games of a game checkpoint replayed with every agent's path: what reports plot.

One batch of ``n`` games (seeded ``seed``), every member of the checkpoint acting for its
agents (deterministically, or sampling from policies seeded with ``seed``), each agent's
position kept after every decision until its game ends.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from uavspec.spec.models import Spec


def play_game_paths(
    checkpoint: Path,
    spec: Spec,
    n: int,
    *,
    seed: int,
    deterministic: bool = True,
    dims: int = 3,
    decimals: int = 3,
) -> list[dict[str, Any]]:
    """``n`` games: each game's ``outcome``, ``winner``, ``length`` (decisions), ``target``
    (the target's position [m] in that game), ``paths`` (agent -> the first ``dims`` coordinates [m]
    after every decision, ``length + 1`` rows, rounded to ``decimals``) and, where the
    scenario has points of interest, ``points`` ((K, 3) [m], rounded likewise)."""
    from uavspec.algos.independent.checkpoint import game_members
    from uavspec.envs.game import BatchedGame
    from uavspec.envs.multi_vector import GameVectorEnv

    members = game_members(checkpoint, GameVectorEnv(spec, n, seed=seed), seed=seed)
    game = BatchedGame(spec, n, seed)
    obs = game.reset()
    points = game.points_of_interest()
    assert game.state is not None
    targets = game.state.target.copy()
    paths = {a: [p.copy()] for a, p in game.positions().items()}
    lengths = np.zeros(n, dtype=np.int64)
    ends: list[dict[str, str]] = [{} for _ in range(n)]
    while not game.done.all():
        running = ~game.done
        actions: dict[str, np.ndarray] = {}
        for member in members:
            actions.update(member.evaluate(obs, {}, deterministic=deterministic))
        step = game.step(actions)
        obs = step.observation
        for a, p in game.positions().items():
            paths[a].append(p.copy())
        lengths += running
        info = next(iter(step.infos.values()))
        for i in np.flatnonzero(running & game.done):
            ends[i] = {"outcome": str(info["outcome"][i]), "winner": str(info["winner"][i])}
    games = []
    for i in range(n):
        record: dict[str, Any] = {
            **ends[i],
            "length": int(lengths[i]),
            "target": [float(x) for x in targets[i].round(decimals)],
            "paths": {
                a: np.stack(p)[: lengths[i] + 1, i, :dims].round(decimals).tolist()
                for a, p in paths.items()
            },
        }
        if points is not None:
            record["points"] = points[i].round(decimals).tolist()
        games.append(record)
    return games


__all__ = ["play_game_paths"]
