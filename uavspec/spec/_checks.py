"""Cross-field checks of a validated spec: what one model cannot see on its own.

Each check returns located problems; the spec's lists and the data's lists share indexes, so
a problem's key path is the data path of the offending entry.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from typing import Any

from pydantic import ValidationError

from uavspec.algos import ALGORITHM_CONFIGS
from uavspec.algos.registry import unknown_hyperparameter
from uavspec.errors import Problem, did_you_mean
from uavspec.sim.dynamics import DYNAMICS
from uavspec.spec._problems import problems_from, show
from uavspec.spec._yaml import KeyPath, SourceMap
from uavspec.spec.distributions import largest
from uavspec.spec.models import Spec
from uavspec.spec.scenario import AnnulusSpawn, FixedSpawn, PerimeterSpawn, UniformBoxSpawn, World
from uavspec.spec.task import Rewards


def _kind(config: Any) -> str:
    return str(config.kind)


def _label(item: Any) -> str:
    return str(item.name or item.kind)


def _label_path(data: Any, path: KeyPath) -> KeyPath:
    """The entry's ``name`` key where it is written, else its ``kind`` key."""
    return (*path, "name") if isinstance(data, dict) and "name" in data else (*path, "kind")


def _unique(
    items: Sequence[Any],
    path: KeyPath,
    data: Any,
    sources: SourceMap,
    what: str,
    *,
    named_only: bool = False,
) -> list[Problem]:
    """Duplicate labels (name, else kind) of ``items``; with ``named_only``, of names alone."""
    problems: list[Problem] = []
    first: dict[str, KeyPath] = {}
    for i, item in enumerate(items):
        if named_only and item.name is None:
            continue
        label = _label(item)
        entry = data[i] if isinstance(data, list) and i < len(data) else None
        if label in first:
            earlier = sources.problem(first[label], "")
            path_here = _label_path(entry, (*path, i))
            here = sources.problem(path_here, "")
            where = f"line {earlier.line}"
            if earlier.file != here.file:
                where = f"{earlier.file}:{earlier.line}"
            message = (
                f"duplicate {what} name {label!r} (also at {where});"
                f" give each {what} a unique 'name'"
            )
            problems.append(sources.problem(path_here, message))
        else:
            first[label] = _label_path(entry, (*path, i))
    return problems


def _get(data: Any, *path: str | int) -> Any:
    for segment in path:
        if isinstance(data, dict):
            data = data.get(str(segment))
        elif isinstance(data, list) and isinstance(segment, int) and segment < len(data):
            data = data[segment]
        else:
            return None
    return data


def unique_names(spec: Spec, data: dict[str, Any], sources: SourceMap) -> list[Problem]:
    """Sensor names per agent, reward term names per reward set, algorithm labels, the fixed
    obstacles' names (where given)."""
    problems = _unique(spec.sensors or [], ("sensors",), data.get("sensors"), sources, "sensor")
    problems += _unique(
        spec.rewards.terms if spec.rewards is not None else [],
        ("rewards", "terms"),
        _get(data, "rewards", "terms"),
        sources,
        "reward term",
    )
    for j, agent in enumerate(spec.scenario.agents):
        base: KeyPath = ("scenario", "agents", j)
        if agent.sensors is not None:
            written = _get(data, *base, "sensors")
            problems += _unique(agent.sensors, (*base, "sensors"), written, sources, "sensor")
        if agent.rewards is not None:
            written = _get(data, *base, "rewards", "terms")
            path = (*base, "rewards", "terms")
            problems += _unique(agent.rewards.terms, path, written, sources, "reward term")
    algorithms = data.get("algorithms")
    problems += _unique(spec.algorithms, ("algorithms",), algorithms, sources, "algorithm")
    fixed: KeyPath = ("scenario", "obstacles", "fixed")
    obstacles = spec.scenario.obstacles.fixed
    problems += _unique(obstacles, fixed, _get(data, *fixed), sources, "obstacle", named_only=True)
    return problems


def locked_actions(spec: Spec, sources: SourceMap) -> list[Problem]:
    """Every ``actions.locked`` entry is an action channel of every agent's dynamics."""
    channels = {
        agent.name: DYNAMICS.get(_kind(agent.dynamics))(agent.dynamics).action_names
        for agent in spec.scenario.agents
    }
    problems, seen = [], set()
    for i, name in enumerate(spec.actions.locked):
        path = ("actions", "locked", i)
        if name in seen:
            problems.append(sources.problem(path, f"action channel {name!r} is locked twice"))
        seen.add(name)
        for agent, names in channels.items():
            if name not in names:
                message = (
                    f"unknown action channel {name!r}{did_you_mean(name, names)}"
                    f" (agent {agent!r} has: {', '.join(names)})"
                )
                problems.append(sources.problem(path, message, at_value=True))
                break
    return problems


def _describe(world: World) -> str:
    z = f"z in [{world.ground:g}, {world.ground + world.ceiling:g}]"
    if world.shape == "planar":
        return f"x in [{world.x[0]:g}, {world.x[1]:g}], y in [{world.y[0]:g}, {world.y[1]:g}]"
    if world.shape == "box":
        return f"x in [{world.x[0]:g}, {world.x[1]:g}], y in [{world.y[0]:g}, {world.y[1]:g}], {z}"
    cx, cy = world.center
    return f"within {world.radius:g} m of ({cx:g}, {cy:g}), {z}"


def _spawn_points(spawn: Any) -> list[tuple[str | None, tuple[float, ...]]]:
    """(key, point) pairs to check; key ``None`` is a box corner that is neither low nor high."""
    if isinstance(spawn, FixedSpawn):
        return [("position", spawn.position)]
    if not isinstance(spawn, UniformBoxSpawn):
        return []
    lo, hi = spawn.low, spawn.high
    corners = set(itertools.product(*zip(lo, hi, strict=True)))
    return [("low", lo), ("high", hi), *((None, c) for c in sorted(corners - {lo, hi}))]


def _dimension_problems(
    spawn: Any, world: World, path: KeyPath, sources: SourceMap
) -> list[Problem]:
    """Planar worlds: 2D points (or z at the altitude) and no height ranges other than the
    altitude; 3D worlds: 3D points and a height range."""
    problems: list[Problem] = []
    for key in ("position", "low", "high"):
        point = getattr(spawn, key, None)
        if point is None:
            continue
        if not world.is_planar and len(point) == 2:
            message = (
                f"{key} {show(list(point))} needs a height in a {world.shape} world: (x, y, z)"
            )
            problems.append(sources.problem((*path, key), message, at_value=True))
        if world.is_planar and len(point) == 3 and point[2] != world.flight_height:
            message = (
                f"{key} {show(list(point))} is off the planar world's flight height"
                f" {world.flight_height:g} m: give (x, y)"
            )
            problems.append(sources.problem((*path, key), message, at_value=True))
    if isinstance(spawn, AnnulusSpawn | PerimeterSpawn):
        if spawn.height is None and not world.is_planar:
            message = f"height (above the ground) is required in a {world.shape} world"
            problems.append(sources.problem(path, message))
        if spawn.height is not None and world.is_planar and spawn.height != (world.altitude,) * 2:
            message = (
                f"height {show(list(spawn.height))} differs from the planar world's altitude"
                f" {world.altitude:g} m: leave height out"
            )
            problems.append(sources.problem((*path, "height"), message, at_value=True))
    return problems


def _spawn_problems(spawn: Any, world: World, path: KeyPath, sources: SourceMap) -> list[Problem]:
    problems: list[Problem] = _dimension_problems(spawn, world, path, sources)
    if problems:
        return problems
    for key, point in _spawn_points(spawn):
        if world.contains(point):  # type: ignore[arg-type]  # a corner has 2 or 3 coordinates
            continue
        what = {"position": "position", "low": "low corner", "high": "high corner"}.get(
            str(key), "spawn box corner"
        )
        message = f"{what} {show(list(point))} is outside the world ({_describe(world)})"
        if key is None and problems:
            break  # low or high already shown to be outside; other corners add nothing
        problems.append(sources.problem((*path, key) if key else path, message, at_value=True))
        if key is None:
            break
    return problems


def _heights_problems(spawn: Any, world: World, path: KeyPath, sources: SourceMap) -> list[Problem]:
    """An annulus or perimeter height range (above the ground) lies within the ceiling."""
    if spawn.height is None or world.is_planar:
        return _dimension_problems(spawn, world, path, sources)
    lo, hi = spawn.height
    if lo >= 0.0 and hi <= world.ceiling:
        return []
    message = (
        f"height [{lo:g}, {hi:g}] above the ground leaves the world"
        f" (heights in [0, {world.ceiling:g}])"
    )
    return [sources.problem((*path, "height"), message, at_value=True)]


def _annulus_problems(
    spawn: AnnulusSpawn,
    world: World,
    path: KeyPath,
    sources: SourceMap,
    parameters: Mapping[str, Any] | None = None,
) -> list[Problem]:
    """The whole annulus (its outer circle) lies inside the world's horizontal extent; an
    outer radius naming a scenario parameter at the largest value that can take."""
    (cx, cy), end = spawn.center, spawn.radius[1]
    if isinstance(end, str):
        value = (parameters or {}).get(end)
        if value is None:
            return _heights_problems(spawn, world, path, sources)  # the model reports it
        outer = largest(value)
    else:
        outer = float(end)
    if world.shape != "cylinder":  # box or planar
        inside = (
            world.x[0] <= cx - outer and cx + outer <= world.x[1]
            and world.y[0] <= cy - outer and cy + outer <= world.y[1]
        )  # fmt: skip
    else:
        inside = ((cx - world.center[0]) ** 2 + (cy - world.center[1]) ** 2) ** 0.5 + outer <= (
            world.radius
        )
    problems = _heights_problems(spawn, world, path, sources)
    if not inside:
        message = (
            f"annulus of outer radius {outer:g} m around ({cx:g}, {cy:g}) is not inside the"
            f" world ({_describe(world)})"
        )
        problems.append(sources.problem((*path, "radius"), message, at_value=True))
    return problems


def _perimeter_problems(
    spawn: PerimeterSpawn, world: World, path: KeyPath, sources: SourceMap
) -> list[Problem]:
    """The perimeter moved ``margin`` inwards still exists (margin within half the width)."""
    problems = _heights_problems(spawn, world, path, sources)
    if world.shape != "cylinder":  # box or planar
        limit = min(world.x[1] - world.x[0], world.y[1] - world.y[0]) / 2.0
    else:
        limit = world.radius
    if spawn.margin > limit:
        message = (
            f"margin must be <= {limit:g} m (half the world's width),"
            f" but got margin={spawn.margin:g}"
        )
        problems.append(sources.problem((*path, "margin"), message, at_value=True))
    return problems


def _region_problems(
    spawn: Any,
    world: World,
    path: KeyPath,
    sources: SourceMap,
    parameters: Mapping[str, Any] | None = None,
) -> list[Problem]:
    """Every spawn kind's region lies inside the world."""
    if isinstance(spawn, AnnulusSpawn):
        return _annulus_problems(spawn, world, path, sources, parameters)
    if isinstance(spawn, PerimeterSpawn):
        return _perimeter_problems(spawn, world, path, sources)
    return _spawn_problems(spawn, world, path, sources)


def positions_in_world(spec: Spec, sources: SourceMap) -> list[Problem]:
    """The regions of every spawn kind, the target's, each agent's and the points of
    interest's, lie inside the world.

    ``fixed`` positions and every corner of a ``uniform_box``; an ``annulus`` entirely (outer
    circle and height range); a ``perimeter`` whose margin leaves a boundary to spawn on.
    """
    world, parameters = spec.scenario.world, spec.scenario.parameters
    problems = _region_problems(
        spec.scenario.target.spawn, world, ("scenario", "target", "spawn"), sources, parameters
    )
    for j, agent in enumerate(spec.scenario.agents):
        problems += _region_problems(
            agent.spawn, world, ("scenario", "agents", j, "spawn"), sources, parameters
        )
    if spec.scenario.points is not None:
        problems += _region_problems(
            spec.scenario.points.spawn, world, ("scenario", "points", "spawn"), sources, parameters
        )
    return problems


def single_agent(spec: Spec, sources: SourceMap) -> list[Problem]:
    """Several agents (or teams) are not simulated yet: refuse them rather than drop them."""
    problems = []
    agents = spec.scenario.agents
    if len(agents) > 1:
        message = (
            f"several agents are not supported yet: the env simulates one, but got"
            f" {len(agents)} ({', '.join(repr(a.name) for a in agents)})"
        )
        problems.append(sources.problem(("scenario", "agents", 1), message))
    for j, agent in enumerate(agents):
        if agent.team is not None:
            message = "teams are not supported yet: a scenario has one agent and no team"
            problems.append(sources.problem(("scenario", "agents", j, "team"), message))
    return problems


def _objectives(
    rewards: Rewards | None, path: KeyPath, data: Any, sources: SourceMap
) -> list[Problem]:
    if rewards is None or rewards.scalarisation is None:
        return []
    objectives = rewards.scalarisation.objectives
    which = "weights" if rewards.scalarisation.weights is not None else "sample"
    if rewards.scalarisation.preference is not None:
        which = "preference"
    problems, used = [], set()
    for i, term in enumerate(rewards.terms):
        objective = term.objective or "main"
        used.add(objective)
        if objective not in objectives:
            written = isinstance(_get(data, "terms", i), dict) and "objective" in data["terms"][i]
            key: KeyPath = (*path, "terms", i, *(("objective",) if written else ()))
            message = (
                f"objective {objective!r} is not in scalarisation.{which}"
                f"{did_you_mean(objective, objectives)} (objectives: {', '.join(objectives)})"
            )
            problems.append(sources.problem(key, message, at_value=written))
    for objective in objectives:
        if objective not in used:
            message = f"objective {objective!r} has no reward term (set 'objective: {objective}')"
            where: KeyPath = (*path, "scalarisation", which)
            if which != "preference":
                where = (*where, objective)
            problems.append(sources.problem(where, message))
    return problems


def scalarisation_objectives(spec: Spec, data: dict[str, Any], sources: SourceMap) -> list[Problem]:
    """With a scalarisation, term objectives and the scalarised objectives match both ways."""
    problems = _objectives(spec.rewards, ("rewards",), data.get("rewards"), sources)
    for j, agent in enumerate(spec.scenario.agents):
        if agent.rewards is not None:
            path = ("scenario", "agents", j, "rewards")
            problems += _objectives(agent.rewards, path, _get(data, *path), sources)
    return problems


def algorithm_configs(spec: Spec, data: dict[str, Any], sources: SourceMap) -> list[Problem]:
    """Each algorithm's kind is registered and its mapping validates against its config model.

    Skipped while no algorithm config is registered. ``kind`` and ``name`` are passed to the
    config model only if it declares them (they belong to the study, not the algorithm).
    """
    if len(ALGORITHM_CONFIGS) == 0:
        return []
    problems = []
    for i, algorithm in enumerate(spec.algorithms):
        if algorithm.kind not in ALGORITHM_CONFIGS:
            known = ALGORITHM_CONFIGS.names()
            message = (
                f"unknown algorithm kind {algorithm.kind!r}{did_you_mean(algorithm.kind, known)}"
                f" (known: {', '.join(known)})"
            )
            problems.append(sources.problem(("algorithms", i, "kind"), message, at_value=True))
            continue
        config = ALGORITHM_CONFIGS.get(algorithm.kind)
        entry = dict(_get(data, "algorithms", i) or {})
        entry.pop("enabled", None)  # the study's switch, not a hyperparameter
        for key in ("kind", "name"):
            if key not in config.model_fields:
                entry.pop(key, None)
        for key in [k for k in entry if k not in config.model_fields]:
            message = unknown_hyperparameter(str(key), algorithm.kind)
            problems.append(sources.problem(("algorithms", i, key), message))
            del entry[key]  # the other keys are still checked
        try:
            config.model_validate(entry)
        except ValidationError as error:
            problems += problems_from(error, config, entry, sources, prefix=("algorithms", i))
    return problems


def airframe_factors(spec: Spec, sources: SourceMap) -> list[Problem]:
    """An agent's ``mass_scale`` / ``thrust_scale`` other than 1 needs dynamics whose state
    carries airframe factors (``plant_scale``: the quadrotor)."""
    import numpy as np

    from uavspec.spec.distributions import describe, is_random

    problems = []
    for i, agent in enumerate(spec.scenario.agents):
        changed = [
            name
            for name in ("mass_scale", "thrust_scale")
            if is_random(getattr(agent, name)) or getattr(agent, name) != 1.0
        ]
        if not changed:
            continue
        dynamics = DYNAMICS.get(_kind(agent.dynamics))(agent.dynamics)
        if "plant_scale" in dynamics.initial_state(np.zeros((1, 3)), np.zeros(1)):
            continue
        for name in changed:
            message = (
                f"{_kind(agent.dynamics)} dynamics have no airframe factors: {name} must be 1, "
                f"but got {describe(getattr(agent, name))} (the quadrotor has them)"
            )
            problems.append(
                sources.problem(("scenario", "agents", i, name), message, at_value=True)
            )
    return problems


def cross_checks(
    spec: Spec, data: dict[str, Any], sources: SourceMap, *, several_agents: bool = False
) -> list[Problem]:
    """Every cross-field check of a validated ``spec`` (``data`` is what was validated).

    ``several_agents`` accepts several agents, teams and outcomes (the multi-agent game,
    :mod:`uavspec.envs.game`); by default they are refused, as the one-agent env and the study
    runner simulate one agent.
    """
    from uavspec.spec._game_checks import game_checks, plays_games
    from uavspec.spec._planar_checks import planar_checks

    several_agents = several_agents or plays_games(spec)
    return [
        *unique_names(spec, data, sources),
        *locked_actions(spec, sources),
        *positions_in_world(spec, sources),
        *planar_checks(spec, sources),
        *([] if several_agents else single_agent(spec, sources)),
        *game_checks(spec, sources, several_agents=several_agents),
        *airframe_factors(spec, sources),
        *scalarisation_objectives(spec, data, sources),
        *algorithm_configs(spec, data, sources),
        *_study_checks(spec, data, sources),
    ]


def _study_checks(spec: Spec, data: dict[str, Any], sources: SourceMap) -> list[Problem]:
    """``curriculum`` and ``evaluation`` (see :mod:`uavspec.spec._study_checks`)."""
    from uavspec.spec._study_checks import study_checks

    return study_checks(spec, data, sources)
