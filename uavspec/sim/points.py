"""Points of interest of a search task: drawn per env at each reset, visited by any agent that
comes within their radius on a physics step of its path (swept, so a point is not flown past
between two decisions). Pure array functions over N envs, M agents and K points."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from uavspec.sim.spawn import sample_spawn
from uavspec.spec.scenario import PointsOfInterest, World


def sample_points(
    config: PointsOfInterest,
    world: World,
    m: int,
    rng: np.random.Generator,
    parameters: Mapping[str, np.ndarray] | None = None,
) -> np.ndarray:
    """(m, K, 3) points [m] for ``m`` envs: point k of every env drawn from ``config.spawn``,
    points in order (point 0 of every env, then point 1, ...); ``parameters``: the envs'
    values of the scenario parameters the spawn names (``radius: [0, R]``)."""
    points = [sample_spawn(config.spawn, world, m, rng, parameters) for _ in range(config.count)]
    return np.stack(points, axis=1)


def new_visits(
    config: PointsOfInterest,
    paths: Sequence[np.ndarray],
    alive: np.ndarray,
    points: np.ndarray,
    visited: np.ndarray,
) -> np.ndarray:
    """(N, M, K) bool: agent ``i`` (alive during the step) came within ``config.radius`` of a
    point not visited before the step, at the end of some physics step of its path.

    ``paths[i]``: agent ``i``'s (R + 1, N, 3) positions at the decision's start and after each
    physics step; ``alive`` (N, M); ``points`` (N, K, 3); ``visited`` (N, K) before the step.
    Several agents reaching the same point on the same step each visit it."""
    out = np.zeros((points.shape[0], len(paths), points.shape[1]), dtype=bool)
    axes = 2 if config.horizontal else 3
    r2 = config.radius * config.radius
    for i, path in enumerate(paths):
        d = path[1:, :, None, :axes] - points[None, :, :, :axes]  # (R, N, K, axes)
        near = np.any(np.sum(d * d, axis=-1) <= r2, axis=0)  # (N, K)
        out[:, i] = near & ~visited & alive[:, i : i + 1]
    return out


__all__ = ["new_visits", "sample_points"]
