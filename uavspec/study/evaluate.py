"""Evaluate a policy over a fixed number of episodes on a batched env.

Success rate with a Wilson 95 % score interval, failures by outcome, mean time to target,
path length and control smoothness (mean squared action change per decision). Optionally the
paths of the first episode of the first ``trajectories`` envs (for plots) and the obstacles of
env 0's first episode.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from statistics import fmean  # exact (fsum): np.mean can vary in the last bit

import numpy as np

from uavspec.envs.vector import UavVectorEnv
from uavspec.sim.types import OUTCOMES, ObstacleArrays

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
    low = 0.0 if successes == 0 else max(0.0, centre - half)  # exact ends, not 1e-19
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return (low, high)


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
    trajectories: list[dict[str, object]] = field(default_factory=list)
    obstacles: dict[str, list[list[float]]] = field(default_factory=dict)

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def obstacle_lists(obstacles: ObstacleArrays, env_index: int) -> dict[str, list[list[float]]]:
    """The real (unpadded) obstacles of one env: cylinders (x, y, r, h), boxes (cx, cy, cz,
    half sizes, cos yaw, sin yaw), spheres (cx, cy, cz, r), in metres."""
    return {
        "cylinders": obstacles.cylinders[env_index][obstacles.cylinder_mask[env_index]].tolist(),
        "boxes": obstacles.boxes[env_index][obstacles.box_mask[env_index]].tolist(),
        "spheres": obstacles.spheres[env_index][obstacles.sphere_mask[env_index]].tolist(),
    }


Row = tuple[str, float, int, float, float]
"""One finished episode: outcome, return, length (decisions), path length [m], mean squared
action change."""


@dataclass
class Episodes:
    """The finished episodes of :func:`run_episodes`, before they are summarised."""

    rows: list[Row]
    control_period: float
    trajectories: list[dict[str, object]] = field(default_factory=list)
    obstacles: dict[str, list[list[float]]] = field(default_factory=dict)


def evaluate(env: UavVectorEnv, act: ActFn, episodes: int, *, trajectories: int = 0) -> Evaluation:
    """Run exactly ``episodes`` episodes (the first ones to finish on each env slot are kept in
    order of env index so the result is deterministic) and summarise them.

    ``trajectories``: keep the positions (rounded to mm) of the first episode of envs
    ``0 .. trajectories-1`` (at most ``num_envs``) and the obstacles of env 0.
    """
    return summarise(run_episodes(env, act, episodes, trajectories=trajectories))


def run_episodes(
    env: UavVectorEnv, act: ActFn, episodes: int, *, trajectories: int = 0
) -> Episodes:
    """The episodes of :func:`evaluate`, unsummarised (several runs can be pooled)."""
    n = env.num_envs
    per_env = -(-episodes // n)
    obs, _ = env.reset()
    sim = env.sim
    position = sim.dynamics.body(sim.state).position.copy()
    kept = min(trajectories, n)
    paths = [[position[i].round(3).tolist()] for i in range(kept)]
    targets = [sim.target[i].round(3).tolist() for i in range(kept)]
    obstacles = obstacle_lists(sim.obstacles, 0) if kept else {}
    path = np.zeros(n)
    smooth = np.zeros(n)
    prev_action = np.zeros((n, sim.action_size))
    finished: list[list[Row]] = [[] for _ in range(n)]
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
        for i in range(kept):
            if not finished[i]:
                paths[i].append(new_position[i].round(3).tolist())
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
    kept_paths = [
        {"outcome": finished[i][0][0], "positions": paths[i], "target": targets[i]}
        for i in range(kept)
    ]
    return Episodes(rows[:episodes], period, kept_paths, obstacles)


def summarise(episodes: Episodes) -> Evaluation:
    """Success rate with its Wilson interval, outcome counts and episode means of ``episodes``."""
    rows, period = episodes.rows, episodes.control_period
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
        mean_return=fmean([r[1] for r in rows]),
        mean_length=fmean([r[2] for r in rows]),
        mean_time_to_target_s=fmean(times) if times else None,
        mean_path_length_m=fmean([r[3] for r in rows]),
        mean_action_change=fmean([r[4] for r in rows]),
        returns=[r[1] for r in rows],
        trajectories=list(episodes.trajectories),
        obstacles=dict(episodes.obstacles),
    )
