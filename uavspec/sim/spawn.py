"""Batched sampling of start and target positions from the spec's spawn distributions."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from uavspec.spec.scenario import (
    AnnulusSpawn,
    FixedSpawn,
    PerimeterSpawn,
    SpawnDistribution,
    UniformBoxSpawn,
    World,
)

Parameters = Mapping[str, np.ndarray]
"""Scenario parameter name -> (n,) values of the rows being drawn (``scenario.parameters``)."""


PARAMETERS = "scenario.parameters"
"""The path prefix of the named scenario parameters."""


def spawn_parameters(values: Mapping[str, np.ndarray], mask: np.ndarray) -> dict[str, np.ndarray]:
    """Scenario parameter name -> the values of the envs of ``mask`` (what
    :func:`~uavspec.sim.spawn.sample_spawn` reads), from the randomiser's ``values``."""
    prefix = PARAMETERS + "."
    return {p[len(prefix) :]: v[mask] for p, v in values.items() if p.startswith(prefix)}


def _end(value: float | str, n: int, parameters: Parameters | None) -> float | np.ndarray:
    """A radius end: the number itself, or the (n,) values of the scenario parameter named."""
    if isinstance(value, str):
        if parameters is None or value not in parameters:
            raise ValueError(f"the spawn's radius names the scenario parameter {value!r}, "
                             "but no values of it were given")  # fmt: skip
        values = np.asarray(parameters[value], dtype=np.float64)
        if values.shape != (n,):
            raise ValueError(f"scenario parameter {value!r} needs {n} values, got {values.shape}")
        return values
    return float(value)


def _annulus(
    dist: AnnulusSpawn,
    world: World,
    n: int,
    rng: np.random.Generator,
    parameters: Parameters | None = None,
) -> np.ndarray:
    """Area-uniform in the annulus: ``rho = sqrt(U(r0^2, r1^2))``, ``phi = U(0, 2 pi)``; a
    named end is each row's value of that scenario parameter (the same number of draws)."""
    r0, r1 = (_end(r, n, parameters) for r in dist.radius)
    rho = np.sqrt(rng.uniform(r0 * r0, r1 * r1, n))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    z = _heights(dist.height, world, n, rng)
    return np.stack([dist.center[0] + rho * np.cos(phi), dist.center[1] + rho * np.sin(phi), z], 1)


def _heights(
    height: tuple[float, float] | None, world: World, n: int, rng: np.random.Generator
) -> np.ndarray:
    """(n,) z [m] from a height range above the ground (a planar world's altitude if none)."""
    if height is None:
        return np.full(n, world.flight_height)
    return world.ground + rng.uniform(height[0], height[1], n)


def _perimeter(dist: PerimeterSpawn, world: World, n: int, rng: np.random.Generator) -> np.ndarray:
    """Uniform by arc length along the wall moved ``margin`` inwards (a rectangle or circle)."""
    m = dist.margin
    u = rng.random(n)
    z = _heights(dist.height, world, n, rng)
    if world.shape == "cylinder":
        rad = world.radius - m
        if rad < 0:
            raise ValueError(f"perimeter margin must be <= world.radius, but got margin={m}")
        phi = 2.0 * np.pi * u
        return np.stack(
            [world.center[0] + rad * np.cos(phi), world.center[1] + rad * np.sin(phi), z], 1
        )
    x0, x1, y0, y1 = world.x[0] + m, world.x[1] - m, world.y[0] + m, world.y[1] - m
    w, h = x1 - x0, y1 - y0
    if w < 0 or h < 0:
        raise ValueError(f"perimeter margin must be <= half the world's width, but got margin={m}")
    s = u * 2.0 * (w + h)  # arc length from (x0, y0), anticlockwise
    x = np.select([s < w, s < w + h, s < 2 * w + h], [x0 + s, x1, x1 - (s - w - h)], x0)
    y = np.select([s < w, s < w + h, s < 2 * w + h], [y0, y0 + (s - w), y1], y1 - (s - 2 * w - h))
    return np.stack([x, y, z], axis=1)


def sample_spawn(
    dist: SpawnDistribution,
    world: World,
    n: int,
    rng: np.random.Generator,
    parameters: Parameters | None = None,
) -> np.ndarray:
    """(n, 3) positions [m] drawn from ``dist``.

    ``fixed`` and ``uniform_box`` are absolute world coordinates; the heights of ``annulus`` and
    ``perimeter`` are above ``world.ground``. In a planar world every z is the world's
    altitude (``ground + altitude``), positions may be 2D and heights left out. ``perimeter`` lies on the world's boundary moved
    ``margin`` inwards, uniform along its length (box: the rectangle, cylinder: the circle).
    ``parameters`` gives the rows' values of the scenario parameters an annulus' radius names.
    """
    if isinstance(dist, FixedSpawn):
        out = np.repeat(_planar_point(dist.position, world)[None], n, axis=0)
    elif isinstance(dist, UniformBoxSpawn):
        low, high = np.asarray(dist.low, dtype=np.float64), np.asarray(dist.high, dtype=np.float64)
        out = _on_the_plane(uniform(rng, low, high, n), world)
    elif isinstance(dist, AnnulusSpawn):
        out = _annulus(dist, world, n, rng, parameters)
    elif isinstance(dist, PerimeterSpawn):
        out = _perimeter(dist, world, n, rng)
    else:
        raise TypeError(f"unknown spawn distribution {type(dist).__name__}")
    if world.is_planar:
        out[:, 2] = world.flight_height  # every body of a planar world flies at its altitude
    return out


def uniform(rng: np.random.Generator, low: np.ndarray, high: np.ndarray, n: int) -> np.ndarray:
    """(n, D) ``rng.uniform(low, high, (n, D))`` for bounds ``low <= high`` (D,): numpy's own
    formula ``low + (high - low) * U`` on the same doubles ``U``, the same numbers without the
    cost of its broadcasting."""
    return low + (high - low) * rng.random((n, low.shape[0]))


def _planar_point(position: tuple[float, ...], world: World) -> np.ndarray:
    """(3,) a fixed position; (x, y) at a planar world's altitude."""
    return _on_the_plane(np.asarray(position, dtype=np.float64)[None], world)[0]


def _on_the_plane(points: np.ndarray, world: World) -> np.ndarray:
    """(n, 3) points, those given as (n, 2) at a planar world's altitude."""
    if points.shape[1] == 3:
        return points
    if not world.is_planar:
        raise ValueError(f"a {world.shape} world needs 3D positions, but got {points.shape[1]}")
    return np.concatenate([points, np.full((points.shape[0], 1), world.flight_height)], axis=1)


__all__ = ["PARAMETERS", "Parameters", "sample_spawn", "spawn_parameters", "uniform"]
