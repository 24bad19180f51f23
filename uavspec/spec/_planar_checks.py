"""Cross-field checks of planar worlds and their zones: what a planar world refuses (3D-only
dynamics, obstacles, sensors, terms and outcomes), zones outside planar worlds, zone names
that no zone has, and fixed starts inside a zone."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from uavspec.errors import Problem, did_you_mean
from uavspec.sim.dynamics import DYNAMICS
from uavspec.spec._yaml import KeyPath, SourceMap
from uavspec.spec.models import Spec
from uavspec.spec.scenario import FixedSpawn

THREE_D_SENSORS = {"rays": "rays see 3D obstacles, walls and the ground; use the `zones` sensor"}
"""Sensor kinds a planar world refuses, with the reason and what to use instead."""
THREE_D_TERMS = {
    "ground_collision": "a planar world has no ground",
    "below_min_height": "every body of a planar world flies at its altitude",
    "height_deviation": "every body of a planar world flies at its altitude",
    "height_alignment": "every body of a planar world flies at its altitude",
    "obstacle_collision": "a planar world has no obstacles (use zones and `zone_penalty`)",
    "obstacle_trigger": "a planar world has no obstacles (use zones and `zone_penalty`)",
}
"""Reward term kinds a planar world refuses, with the reason."""
THREE_D_OUTCOMES = {"below_height": "every body of a planar world flies at its altitude"}
"""Outcome kinds a planar world refuses, with the reason."""


def _sensors(spec: Spec) -> Iterator[tuple[KeyPath, Any]]:
    for i, sensor in enumerate(spec.sensors or []):
        yield ("sensors", i), sensor
    for j, agent in enumerate(spec.scenario.agents):
        for i, sensor in enumerate(agent.sensors or []):
            yield ("scenario", "agents", j, "sensors", i), sensor


def _terms(spec: Spec) -> Iterator[tuple[KeyPath, Any]]:
    if spec.rewards is not None:
        for i, term in enumerate(spec.rewards.terms):
            yield ("rewards", "terms", i), term
    for j, agent in enumerate(spec.scenario.agents):
        if agent.rewards is not None:
            for i, term in enumerate(agent.rewards.terms):
                yield ("scenario", "agents", j, "rewards", "terms", i), term


def _plugins(spec: Spec) -> Iterator[tuple[KeyPath, Any, dict[str, str]]]:
    """Every sensor, reward term and outcome with its path and the kinds a plane refuses."""
    for path, sensor in _sensors(spec):
        yield path, sensor, THREE_D_SENSORS
    for path, term in _terms(spec):
        yield path, term, THREE_D_TERMS
    for i, outcome in enumerate(spec.outcomes):
        yield ("outcomes", i), outcome, THREE_D_OUTCOMES


def _refused(spec: Spec, sources: SourceMap) -> list[Problem]:
    """What a planar world cannot hold: dynamics that leave their height, obstacles, and the
    3D-only sensors, terms and outcomes."""
    problems = []
    for j, agent in enumerate(spec.scenario.agents):
        kind = str(getattr(agent.dynamics, "kind", ""))
        if not DYNAMICS.get(kind).planar:
            planar = [k for k, model in DYNAMICS.items() if model.planar]
            message = (
                f"{kind} dynamics cannot fly in a planar world (they leave the altitude); "
                f"planar dynamics: {', '.join(planar)}"
            )
            path: KeyPath = ("scenario", "agents", j, "dynamics", "kind")
            problems.append(sources.problem(path, message, at_value=True))
    obstacles = spec.scenario.obstacles
    if obstacles.count_range != (0, 0):
        message = "a planar world has no trees: count must be 0 (use scenario.zones)"
        problems.append(sources.problem(("scenario", "obstacles", "count"), message))
    if obstacles.fixed:
        message = "a planar world has no obstacles: remove them (use scenario.zones)"
        problems.append(sources.problem(("scenario", "obstacles", "fixed"), message))
    for path, plugin, refused in _plugins(spec):
        kind = str(getattr(plugin, "kind", ""))
        if kind in refused:
            message = f"{kind} is not for a planar world: {refused[kind]}"
            problems.append(sources.problem((*path, "kind"), message, at_value=True))
    return problems


ZONE_READERS = ("zones", "zone_penalty", "in_zone")
"""The sensor, term and outcome kinds that read ``scenario.zones``."""


def _zone_names(spec: Spec, sources: SourceMap) -> list[Problem]:
    """A sensor, term or outcome that reads zones has some; every zone it names (its
    ``zones``) is a zone of the scenario; a ``zones`` sensor's ``nearest`` is within them."""
    known = [z.name for z in spec.scenario.zones]
    problems = []
    for path, plugin, _ in _plugins(spec):
        kind = str(getattr(plugin, "kind", ""))
        if kind in ZONE_READERS and not known:
            message = f"{kind} reads scenario.zones, which this spec lacks (add zones)"
            problems.append(sources.problem((*path, "kind"), message, at_value=True))
            continue
        seen = getattr(plugin, "zones", None) or known
        if kind == "zones" and plugin.nearest > len(seen):
            message = (
                f"nearest must be <= the {len(seen)} zones the sensor sees, but got "
                f"nearest={plugin.nearest}"
            )
            problems.append(sources.problem((*path, "nearest"), message, at_value=True))
        for k, name in enumerate(getattr(plugin, "zones", None) or []):
            if name not in known:
                message = (
                    f"zones must name zones of scenario.zones ({', '.join(map(repr, known))}),"
                    f" but got {name!r}{did_you_mean(name, known)}"
                )
                problems.append(sources.problem((*path, "zones", k), message, at_value=True))
    return problems


def _fixed_starts(spec: Spec, sources: SourceMap) -> list[Problem]:
    """No agent starts at a fixed position inside a zone (it would be in it at once)."""
    import numpy as np

    from uavspec.sim.zones import contains

    geometry, problems = spec.scenario.zone_geometry, []
    if len(geometry) == 0:
        return []
    for j, agent in enumerate(spec.scenario.agents):
        if isinstance(agent.spawn, FixedSpawn):
            inside = contains(geometry, np.array([agent.spawn.position[:2]]))[0]
            for z in np.flatnonzero(inside):
                message = f"the agent starts inside zone {geometry.names[z]!r}"
                path: KeyPath = ("scenario", "agents", j, "spawn", "position")
                problems.append(sources.problem(path, message, at_value=True))
    return problems


def planar_checks(spec: Spec, sources: SourceMap) -> list[Problem]:
    """A planar world's refusals and zone names; zones outside a planar world."""
    world = spec.scenario.world
    if not world.is_planar:
        if not spec.scenario.zones:
            return _zone_names(spec, sources)  # readers of zones in a world without any
        message = (
            f"zones are for planar worlds, but got world.shape={world.shape!r} "
            "(set world: {shape: planar, altitude: ...})"
        )
        return [sources.problem(("scenario", "zones"), message)]
    return [*_refused(spec, sources), *_zone_names(spec, sources), *_fixed_starts(spec, sources)]


__all__ = ["THREE_D_OUTCOMES", "THREE_D_SENSORS", "THREE_D_TERMS", "ZONE_READERS", "planar_checks"]
