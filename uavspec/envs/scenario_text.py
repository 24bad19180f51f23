"""A scenario in words: the world, its obstacles, spawn and target regions, wind and sensor
noise (:func:`describe_world`), and what a stage or an evaluation scenario changes in it
(:func:`describe_changes`, e.g. ``obstacles.count: 4-12 -> 14-18``)."""

from __future__ import annotations

from typing import Any

from uavspec.spec.distributions import describe
from uavspec.spec.models import Spec

MAX_FIXED = 6
"""Fixed obstacles listed one by one; more are counted."""


def _num(value: Any) -> str:
    """A number as short text (``3``, ``0.25``), a distribution by its description."""
    return f"{value:g}" if isinstance(value, int | float) else describe(value)


def _vec(values: Any) -> str:
    return "(" + ", ".join(_num(v) for v in values) + ")"


def _span(values: Any) -> str:
    """A [low, high] range as ``low-high`` (one number when they are equal)."""
    low, high = values
    if low == high:
        return _num(low)
    negative = any(isinstance(v, int | float) and v < 0 for v in (low, high))
    return f"{_num(low)} to {_num(high)}" if negative else f"{_num(low)}-{_num(high)}"


def describe_spawn(spawn: Any) -> str:
    """A spawn distribution (agent or target) in words."""
    if spawn.kind == "fixed":
        return f"fixed at {_vec(spawn.position)} m"
    if spawn.kind == "uniform_box":
        return f"uniform in the box {_vec(spawn.low)} to {_vec(spawn.high)} m"
    if spawn.kind == "annulus":
        return (
            f"uniform in a ring about {_vec(spawn.center)}, radius {_span(spawn.radius)} m, "
            f"height {_height(spawn.height)}"
        )
    return f"on the boundary {_num(spawn.margin)} m inside, height {_height(spawn.height)}"


def _height(height: Any) -> str:
    return "the world's altitude" if height is None else f"{_span(height)} m"


def _fixed_obstacle(obstacle: Any) -> str:
    if obstacle.kind == "cylinder":
        return (
            f"cylinder at {_vec(obstacle.position)} r {_num(obstacle.radius)} m "
            f"h {_num(obstacle.height)} m"
        )
    if obstacle.kind == "box":
        return f"box at {_vec(obstacle.center)} size {_vec(obstacle.size)} m"
    return f"sphere at {_vec(obstacle.center)} r {_num(obstacle.radius)} m"


def _obstacle_lines(spec: Spec) -> list[str]:
    obstacles = spec.scenario.obstacles
    fixed = obstacles.fixed
    lines = [f"fixed obstacles: {len(fixed) or 'none'}"]
    lines += [f"  {_fixed_obstacle(o)}" for o in fixed[:MAX_FIXED]]
    if len(fixed) > MAX_FIXED:
        lines.append(f"  ... and {len(fixed) - MAX_FIXED} more")
    low, high = obstacles.count_range
    if high == 0:
        return [*lines, "random trees: none"]
    region = "the whole world"
    if obstacles.region_x is not None or obstacles.region_y is not None:
        world = spec.scenario.world
        x = obstacles.region_x or world.x
        y = obstacles.region_y or world.y
        region = f"x {_span(x)} m, y {_span(y)} m"
    layout = (
        f"one fixed layout (layout_seed {obstacles.layout_seed})"
        if obstacles.layout_seed is not None
        else "a new random layout every episode"
    )
    lines.append(
        f"random trees: {_span((low, high))}, radius {_span(obstacles.radius)} m, height "
        f"{_span(obstacles.height)} m, in {region}; at least {_num(obstacles.min_spacing)} m "
        f"apart, none within {_num(obstacles.keep_out)} m of the start or target; {layout}"
    )
    return lines


def _wind(spec: Spec) -> str:
    wind = spec.scenario.wind
    parts = []
    if any(wind.constant):
        parts.append(f"constant {_vec(wind.constant)} m/s")
    if wind.speed != 0:
        parts.append(f"{_num(wind.speed)} m/s towards {_num(wind.direction_deg)} deg")
    if wind.gust_std != 0:
        parts.append(f"gusts std {_num(wind.gust_std)} m/s (tau {_num(wind.gust_tau)} s)")
    return "wind: " + (", ".join(parts) if parts else "none")


def _noise(spec: Spec) -> str:
    parts = []
    for cfg in spec.agent_sensors(0):
        bits = []
        if cfg.noise_std != 0:
            bits.append(f"noise std {_num(cfg.noise_std)}")
        if cfg.dropout != 0:
            bits.append(f"dropout {_num(cfg.dropout)}")
        if bits:
            parts.append(f"{cfg.kind} {', '.join(bits)}")
    return "sensor noise: " + ("; ".join(parts) if parts else "none")


def _zone_line(zone: Any) -> str:
    if zone.kind == "disc":
        return f"zone {zone.name!r}: disc about {_vec(zone.center)} r {zone.radius:g} m"
    return (
        f"zone {zone.name!r}: polygon of {len(zone.vertices)} vertices {_vec(zone.vertices[0])} ..."
    )


def describe_world(spec: Spec) -> list[str]:
    """The world of ``spec`` in words, one fact a line."""
    world = spec.scenario.world
    (x0, x1), (y0, y1) = world.x, world.y
    if world.shape == "planar":
        area = f"planar x {_span(world.x)} m, y {_span(world.y)} m ({x1 - x0:g} x {y1 - y0:g} m)"
        lines = [f"world: {area}, every body at {world.flight_height:g} m (no ground, no ceiling)"]
        lines += [_zone_line(z) for z in spec.scenario.zones]
    else:
        if world.shape == "box":
            area = f"box x {_span(world.x)} m, y {_span(world.y)} m ({x1 - x0:g} x {y1 - y0:g} m)"
        else:
            area = f"cylinder of radius {world.radius:g} m about {_vec(world.center)}"
        ceiling = f"ceiling {world.ceiling:g} m above it"
        lines = [f"world: {area}, ground at {world.ground:g} m, {ceiling}"]
    lines += _obstacle_lines(spec)
    for agent in spec.scenario.agents:
        yaw = f"heading {_span(agent.yaw_deg)} deg" + (
            " from the target's bearing" if agent.face_target else ""
        )
        lines.append(f"start of {agent.name!r}: {describe_spawn(agent.spawn)}, {yaw}")
    target = spec.scenario.target
    lines.append(f"target: {describe_spawn(target.spawn)}; reached within {target.radius:g} m")
    lines += [_wind(spec), _noise(spec)]
    return lines


# --- changes -------------------------------------------------------------------------------

_SKIP = ("curriculum", "evaluation", "algorithms", "report", "description")


def _flat(value: Any, prefix: str, out: dict[str, Any]) -> None:
    """Dotted paths of a dumped spec; list entries by ``name``, else ``kind``, else index."""
    if isinstance(value, dict):
        for key, item in value.items():
            _flat(item, f"{prefix}.{key}" if prefix else str(key), out)
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        keys = [v.get("name") or v.get("kind") for v in value]
        unique = None not in keys and len(set(keys)) == len(keys)
        for index, item in enumerate(value):
            _flat(item, f"{prefix}.{keys[index] if unique else index}", out)
    else:
        out[prefix] = value


def _text(value: Any) -> str:
    if value is None:
        return "none"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int | float):
        return _num(value)
    numbers = isinstance(value, list) and all(isinstance(v, int | float) for v in value)
    if numbers and len(value) == 2 and value[0] < value[1]:  # a [low, high] range
        return _span(value)
    if isinstance(value, list):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    if isinstance(value, dict):
        rest = ", ".join(f"{k} {_text(v)}" for k, v in value.items() if k != "kind")
        return f"{value.get('kind', '')} ({rest})" if rest else str(value.get("kind"))
    return str(value)


def _dumped(spec: Spec) -> dict[str, Any]:
    return {k: v for k, v in spec.model_dump(mode="json").items() if k not in _SKIP}


def _at(data: Any, path: str) -> Any:
    """The value at a dotted path of :func:`_flat` (list entries by name, kind or index)."""
    for part in path.split("."):
        if isinstance(data, list):
            named = [v for v in data if part in (v.get("name"), v.get("kind"))]
            data = named[0] if named else data[int(part)]
        else:
            data = data[part]
    return data


def describe_changes(base: Spec, changed: Spec) -> list[str]:
    """What ``changed`` sets differently from ``base``: ``path: old -> new`` a line (paths
    without the leading ``scenario.``; the study sections themselves are left out). A part
    whose ``kind`` changes (a spawn region, a sensor) is shown whole."""
    raw_old, raw_new = _dumped(base), _dumped(changed)
    old: dict[str, Any] = {}
    new: dict[str, Any] = {}
    _flat(raw_old, "", old)
    _flat(raw_new, "", new)
    whole = [
        path.removesuffix(".kind")
        for path in old
        if path.endswith(".kind") and path in new and old[path] != new[path]
    ]
    lines, done = [], set()
    for path in [*new, *(p for p in old if p not in new)]:
        part = next((w for w in whole if path.startswith(w + ".")), None)
        if part is not None:
            if part not in done:
                done.add(part)
                before, after = _at(raw_old, part), _at(raw_new, part)
                lines.append(f"{part.removeprefix('scenario.')}: {_text(before)} -> {_text(after)}")
            continue
        before, after = old.get(path), new.get(path)
        if before != after:
            lines.append(f"{path.removeprefix('scenario.')}: {_text(before)} -> {_text(after)}")
    return lines


__all__ = ["describe_changes", "describe_spawn", "describe_world"]
