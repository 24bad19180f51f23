"""Evaluate a policy over a fixed number of episodes on a batched env.

Success rate with a Wilson 95 % score interval, failures by outcome, mean time to target,
path length and control smoothness (mean squared action change per decision).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from uavspec.envs.vector import UavVectorEnv
from uavspec.sim.types import OUTCOMES

ActFn = Callable[[np.ndarray], np.ndarray]
"""(N, D) observations -> (N, A) actions in [-1, 1]."""


def wilson_interval(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion (95 % for the default z)."""
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    denom = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass
class Evaluation:
    episodes: int
    successes: int
    success_rate: float
    success_interval: tuple[float, float]
    outcomes: dict[str, int]
    mean_return: float
    mean_length: float
    mean_time_to_target_s: float | None
    mean_path_length_m: float
    mean_action_change: float
    returns: list[float] = field(default_factory=list)

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def evaluate(env: UavVectorEnv, act: ActFn, episodes: int) -> Evaluation:
    """Run exactly ``episodes`` episodes (the first ones to finish on each env slot are kept in
    order of env index so the result is deterministic) and summarise them."""
    n = env.num_envs
    per_env = -(-episodes // n)
    obs, _ = env.reset()
    sim = env.sim
    position = sim.dynamics.body(sim.state).position.copy()
    path = np.zeros(n)
    smooth = np.zeros(n)
    prev_action = np.zeros((n, sim.action_size))
    finished: list[list[tuple[str, float, int, float, float]]] = [[] for _ in range(n)]
    period = sim.scene.control_period
    ret = np.zeros(n)
    length = np.zeros(n, dtype=np.int64)
    while min(len(f) for f in finished) < per_env:
        action = np.clip(act(obs), -1.0, 1.0)
        result = sim.step(action)
        new_position = sim.dynamics.body(sim.state).position
        path += np.linalg.norm(new_position - position, axis=1)
        smooth += np.sum((sim.action - prev_action) ** 2, axis=1)
        prev_action = sim.action.copy()
        ret += result.reward
        length += 1
        done = result.terminated | result.truncated
        obs = result.observation
        for i in np.flatnonzero(done):
            if len(finished[i]) < per_env:
                finished[i].append(
                    (
                        OUTCOMES[int(result.outcome[i])],
                        float(ret[i]),
                        int(length[i]),
                        float(path[i]),
                        float(smooth[i] / max(length[i], 1)),
                    )
                )
        if done.any():
            obs = obs.copy()
            obs[done] = sim.reset(done)[done]
            ret[done], length[done], path[done], smooth[done] = 0.0, 0, 0.0, 0.0
            prev_action[done] = 0.0
        position = sim.dynamics.body(sim.state).position.copy()
    rows = [
        row for slot in range(per_env) for env_rows in finished for row in env_rows[slot : slot + 1]
    ]
    rows = rows[:episodes]
    outcomes = {name: 0 for name in OUTCOMES[1:]}
    for row in rows:
        outcomes[row[0]] += 1
    successes = outcomes["success"]
    times = [row[2] * period for row in rows if row[0] == "success"]
    return Evaluation(
        episodes=len(rows),
        successes=successes,
        success_rate=successes / max(len(rows), 1),
        success_interval=wilson_interval(successes, len(rows)),
        outcomes=outcomes,
        mean_return=float(np.mean([r[1] for r in rows])),
        mean_length=float(np.mean([r[2] for r in rows])),
        mean_time_to_target_s=float(np.mean(times)) if times else None,
        mean_path_length_m=float(np.mean([r[3] for r in rows])),
        mean_action_change=float(np.mean([r[4] for r in rows])),
        returns=[r[1] for r in rows],
    )
