"""Several agents in N worlds at once: the game's state and its pure transition functions.

Shapes are env-major. Agents with equal dynamics config, sensors and action channels form a
*group* (derived from the spec, :func:`uavspec.envs.compiler.compile_world`); a group's M_g
agents are flattened to ``N * M_g`` rows, row ``n * M_g + k`` being agent ``k`` of the group in
env ``n``. Every one-agent kernel and plugin (dynamics, sensors, reward terms, events) runs
unchanged on those rows, each row reading its own env's target and obstacles (repeated per
row). Agent-agent quantities (relative sensors, outcomes) see every agent by name.

The functions, in the order a step calls them::

    state          = initial(world, draws, mask, streams, state)   # reset the envs of mask
    state, paths   = transition(world, state, actions, streams)    # actions: name -> (N, A)
    frames         = frames_of(world, state)                       # per group, what is read
    end            = terminal(world, state, frames, paths)         # events, outcomes, alive
    state          = replace(state, alive=end.alive)

Observations and rewards read the frames through the sensors' pipelines and the agents' reward
functions (:mod:`uavspec.envs.game`), which keep the per-env memory that frame stacks, noise
and stateful reward terms need. Generators are passed explicitly (``Streams``); nothing here
keeps state. A dead agent is frozen where it died, its action is zero and it earns nothing
after its death step; a game ends when an outcome fires, a team is eliminated
(``termination.elimination``), every agent is dead, or at ``termination.max_steps``.

The one-agent simulator (:class:`uavspec.envs.core.BatchedSim`) is a world of one group of
one agent and no outcomes, stepped by these functions (its events are :func:`events_of`, the
first part of ``terminal``; nobody dies, an ended episode steps on until it is reset), so a
one-agent game gives its numbers: the same seed, the same arrays and draws in the same order.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import MISSING, dataclass, replace
from dataclasses import fields as dataclass_fields
from functools import cached_property
from typing import Any

import numpy as np

from uavspec.sensors._pipeline import take_frame
from uavspec.sensors.base import Sensor
from uavspec.sensors.relative import TARGET
from uavspec.sim import _jit, _rows_kernel, _terminal_kernel
from uavspec.sim._ufunc import clip
from uavspec.sim.dynamics import Dynamics
from uavspec.sim.dynamics._quadrotor_kernel import PLANT_SCALE
from uavspec.sim.events import detect_events
from uavspec.sim.goals import dynamics_action
from uavspec.sim.layout import sample_obstacles
from uavspec.sim.outcomes import TIE, Bodies, Outcome, elimination, first_outcome
from uavspec.sim.placement import (
    OBSTACLE_FIELDS,
    clear_of_obstacles,
    padded_obstacles,
    size_fixed_obstacles,
)
from uavspec.sim.points import new_visits, sample_points
from uavspec.sim.rotation import heading, quat_yaw
from uavspec.sim.spawn import sample_spawn, spawn_parameters
from uavspec.sim.types import (
    OUTCOMES,
    BodyState,
    Events,
    Frame,
    ObstacleArrays,
    SceneInfo,
    State,
    _built,
    take_body,
)
from uavspec.sim.wind import WindParams, air_velocity, wind_init, wind_step
from uavspec.spec.models import Spec
from uavspec.spec.scenario import GoalChoice

ELIMINATED = "eliminated"
"""The game outcome when no outcome fired and every agent of some team is out of play (its
own events ended its episode, now or before) while another team has an agent in play
(``termination.elimination``, on by default); the winner is the only team left in play, or
``tie`` when several are (:func:`uavspec.sim.outcomes.elimination`)."""
ALL_ENDED = "all_ended"
"""The game outcome when every agent's episode ended by its own events (success, a crash,
leaving the world: each agent's ``event``) and no outcome fired."""
TIMEOUT = "timeout"
"""The game outcome at ``termination.max_steps`` when no outcome fired."""
RUNNING = "running"
CRASH_AGENT = "crash_agent"
"""An agent's own ``event`` (game infos only, after :data:`~uavspec.sim.types.OUTCOMES`) when a
``collision`` outcome fired with the agent in a colliding pair: it crashed into another."""
GAME_EVENTS: tuple[str, ...] = (*OUTCOMES, CRASH_AGENT)
"""The names of an agent's ``event`` in a game: the one-agent outcomes, then ``crash_agent``."""


@dataclass(frozen=True)
class Group:
    """Agents stepped as one: equal dynamics config, sensors and action channels."""

    agents: tuple[str, ...]  # names, in scenario order
    indices: tuple[int, ...]  # their indexes in scenario.agents
    dynamics: Dynamics[Any]
    scene: SceneInfo
    sensors: list[Sensor]
    locked: np.ndarray  # (A,) bool: channels held at neutral
    goal_choice: GoalChoice | None = None  # a tuple action (:mod:`uavspec.sim.goals`)

    @cached_property
    def size(self) -> int:
        """M_g, the agents of the group."""
        return len(self.agents)

    @cached_property
    def width(self) -> int:
        """A, the dynamics' action channels."""
        return len(self.dynamics.action_names)

    @cached_property
    def any_locked(self) -> bool:
        """Some action channel is held at neutral (``locked``)."""
        return bool(self.locked.any())

    def rows(self, n: int, k: int) -> np.ndarray:
        """(N,) the rows of the group's agent ``k`` in its ``n * M_g`` flattened rows."""
        return np.arange(n) * self.size + k


@dataclass(frozen=True)
class World:
    """Everything static about a game: the spec, its groups and outcomes.

    ``accelerations``: whether the state and the frames carry each body's acceleration (a
    game's always do; the one-agent simulator's only when a sensor or reward term reads it,
    :class:`~uavspec.envs.core.BatchedSim`, else the frames' bodies have none)."""

    spec: Spec
    groups: tuple[Group, ...]
    outcomes: tuple[Outcome, ...]
    obstacle_widths: tuple[int, int, int]
    accelerations: bool = True

    @cached_property
    def agents(self) -> tuple[str, ...]:
        """Every agent's name, in scenario order (the columns of ``alive``)."""
        return tuple(a.name for a in self.spec.scenario.agents)

    @cached_property
    def agent_set(self) -> frozenset[str]:
        """Every agent's name, as a set (what a step's actions may name)."""
        return frozenset(self.agents)

    @cached_property
    def goal_choice(self) -> bool:
        """Whether some group picks goal points (a tuple action, :mod:`uavspec.sim.goals`)."""
        return any(group.goal_choice is not None for group in self.groups)

    def place(self, name: str) -> tuple[int, int]:
        """``(group, index in the group)`` of agent ``name``."""
        for g, group in enumerate(self.groups):
            if name in group.agents:
                return g, group.agents.index(name)
        raise KeyError(f"no agent named {name!r}; agents: {', '.join(self.agents)}")

    @property
    def teams(self) -> tuple[str, ...]:
        """Every agent's team (its ``team``, else its own name), in scenario order."""
        return tuple(a.team or a.name for a in self.spec.scenario.agents)

    @property
    def outcome_names(self) -> tuple[str, ...]:
        """Game outcome codes: running, the spec's outcomes in order, eliminated, all_ended,
        timeout."""
        return (RUNNING, *(o.name for o in self.outcomes), ELIMINATED, ALL_ENDED, TIMEOUT)

    @cached_property
    def team_members(self) -> dict[str, tuple[str, ...]]:
        """Team name -> its agents' names, in scenario order (:func:`_team_members`, derived
        once; read, never changed)."""
        return _team_members(self)

    @cached_property
    def end_tables(self) -> EndTables:
        """The end-of-step tables of this world (:func:`end_tables`), derived once."""
        return end_tables(self)


@dataclass(frozen=True)
class Streams:
    """The generators a game draws from: scenario sampling and wind gusts."""

    scenario: np.random.Generator
    wind: np.random.Generator


@dataclass(frozen=True)
class Draws:
    """The per-env values of the randomised parameters (:mod:`uavspec.envs.randomise`)."""

    values: Mapping[str, np.ndarray]  # dotted path -> (N,)
    random: Sequence[str]  # the paths drawn from a distribution


@dataclass(frozen=True)
class WorldState:
    """N games. Per group ``g``, rows ``N * M_g``: ``dynamics[g]``, ``action[g]``,
    ``obstacles[g]`` (each row its env's). Per env: ``target`` (N, 3), ``world_obstacles``,
    ``steps`` (N,), ``gust`` (N, 3), ``wind``; ``alive`` (N, M) in scenario order.

    A cached property of the state may depend on ``alive`` alone: :func:`transition` copies
    the instance's dict, cached values included, into the state it makes (:func:`_stepped`)."""

    dynamics: tuple[State, ...]
    action: tuple[np.ndarray, ...]
    obstacles: tuple[ObstacleArrays, ...]
    target: np.ndarray
    world_obstacles: ObstacleArrays
    steps: np.ndarray
    gust: np.ndarray
    wind: WindParams
    alive: np.ndarray
    acceleration: tuple[np.ndarray, ...] = ()
    points: np.ndarray | None = None  # (N, K, 3) m: points of interest (scenario.points)
    visited: np.ndarray | None = None  # (N, K) bool: visited this episode
    new_visits: np.ndarray | None = None  # (N, M, K) bool: visited on the last step, by agent
    """Per group (N * M_g, 3): the mean world acceleration over the last decision [m/s^2],
    0 after a reset and for the dead (what the frames' bodies carry)."""

    @property
    def num_envs(self) -> int:
        return int(self.steps.shape[0])

    @cached_property
    def everyone_alive(self) -> bool:
        """Whether every agent is alive in every env (no row to freeze or zero); kept by the
        states :func:`transition` makes from this one (their ``alive`` is this one's)."""
        return bool(np.count_nonzero(self.alive) == self.alive.size)


@dataclass(frozen=True)
class Terminal:
    """What the last step decided, for N games and M agents (scenario order).

    ``events[g]``: the one-agent events of group ``g``'s rows. ``terminated`` / ``truncated``
    (N, M): this step ended the agent's episode (its own event, or the game's end); each holds
    once per agent and episode. ``alive`` (N, M) after the step. ``outcome`` (N,) index into
    :attr:`World.outcome_names`; ``winner`` (N,) the winning team, ``tie``, or ``""``.
    ``collided`` (N, M): the agent crashed into another (a ``collision`` outcome that fired).
    """

    events: tuple[Events, ...]
    terminated: np.ndarray
    truncated: np.ndarray
    alive: np.ndarray
    outcome: np.ndarray
    winner: np.ndarray
    collided: np.ndarray

    @property
    def done(self) -> np.ndarray:
        """(N,) the game is over (every agent's episode has ended)."""
        return ~_any_agent(self.alive)


def _any_agent(flags: np.ndarray) -> np.ndarray:
    """(N,) ``flags.any(axis=1)`` of (N, M) bools, column by column (numpy reduces a short
    axis slowly)."""
    out = flags[:, 0].copy()
    for j in range(1, flags.shape[1]):
        out |= flags[:, j]
    return out


_FRAME_DEFAULTS = {f.name: f.default for f in dataclass_fields(Frame) if f.default is not MISSING}
"""The fields of :class:`~uavspec.sim.types.Frame` that have defaults, and their defaults."""

# --- reset ------------------------------------------------------------------------------


def _assign(
    old: np.ndarray | None, rows: np.ndarray, value: np.ndarray, n: int, in_place: bool = False
) -> np.ndarray:
    """``old`` (a copy, or ``old`` itself ``in_place``; zeros when None) with ``rows`` set to
    ``value``."""
    if old is None:
        out = np.zeros((n, *value.shape[1:]), dtype=value.dtype)
    else:
        out = old if in_place else old.copy()
    out[rows] = value
    return out


def _filled(
    old: np.ndarray | None,
    rows: np.ndarray,
    shape: tuple[int, ...],
    dtype: Any = np.float64,
    fill: float = 0.0,
    in_place: bool = False,
) -> np.ndarray:
    """A copy of ``old`` (or ``old`` itself ``in_place``) with the ``rows`` set to ``fill``;
    ``shape`` of ``fill`` when None."""
    if old is None:
        return np.full(shape, fill, dtype=dtype)
    out = old if in_place else old.copy()
    out[rows] = fill
    return out


def _plant(draws: Draws, indices: Sequence[int], mask: np.ndarray) -> np.ndarray:
    """(m * M_g, 2) airframe factors (mass, thrust) of the agents ``indices``, env-major."""
    per_agent = [
        np.stack([draws.values[f"scenario.agents.{i}.{p}"][mask] for p in _PLANT], 1)
        for i in indices
    ]
    return per_agent[0] if len(indices) == 1 else np.stack(per_agent, axis=1).reshape(-1, 2)


_PLANT = ("mass_scale", "thrust_scale")
_WIND_PATHS = tuple(f"scenario.wind.{p}" for p in ("speed", "direction_deg", "gust_std"))


def _spawns(world: World, draws: Draws, mask: np.ndarray, m: int, rng: np.random.Generator) -> Any:
    """Target, obstacles, starts and yaws of the ``m`` envs of ``mask`` (the one-agent order
    of draws: target, starts, layout, clearing, yaws)."""
    scenario = world.spec.scenario
    agents = scenario.agents
    ground = world.groups[0].scene.ground
    params = spawn_parameters(draws.values, mask)
    target = sample_spawn(scenario.target.spawn, scenario.world, m, rng, params)
    starts = [sample_spawn(a.spawn, scenario.world, m, rng, params) for a in agents]
    if world.obstacle_widths == (0, 0, 0):  # an open field: nothing to lay out or clear of
        layout = ObstacleArrays.empty(m)
        return target, layout, starts, _yaws(agents, starts, target, m, rng)
    keep_points = np.stack([*starts, target], axis=1)
    layout = padded_obstacles(
        sample_obstacles(scenario.obstacles, scenario.world, m, rng, keep_points),
        world.obstacle_widths,
    )
    size_fixed_obstacles(layout, scenario.obstacles.fixed, draws.values, draws.random, mask)
    keep_out = float(getattr(scenario.obstacles, "keep_out", 0.0))
    scenes = {i: g.scene for g in world.groups for i in g.indices}
    for i, agent in enumerate(agents):
        gap = max(keep_out, scenes[i].collision_radius + scenes[i].trigger_margin)
        starts[i] = clear_of_obstacles(
            starts[i], agent.spawn, layout, gap, scenario.world, ground, rng, params
        )
    target = clear_of_obstacles(
        target, scenario.target.spawn, layout, keep_out, scenario.world, ground, rng, params
    )
    return target, layout, starts, _yaws(agents, starts, target, m, rng)


def _yaws(
    agents: Sequence[Any],
    starts: Sequence[np.ndarray],
    target: np.ndarray,
    m: int,
    rng: np.random.Generator,
) -> list[np.ndarray]:
    """Each agent's (m,) initial yaw [rad]: uniform in its ``yaw_deg``, turned towards the
    target when it faces it."""
    yaws = []
    for agent, start in zip(agents, starts, strict=True):
        yaw = np.deg2rad(rng.uniform(agent.yaw_deg[0], agent.yaw_deg[1], size=m))
        if agent.face_target:
            yaw = yaw + heading(target - start)
        yaws.append(yaw)
    return yaws


def initial(
    world: World,
    draws: Draws,
    mask: np.ndarray,
    streams: Streams,
    state: WorldState | None = None,
    *,
    in_place: bool = False,
) -> WorldState:
    """A new episode in the envs where ``mask`` (N,) holds; the others keep ``state`` (every
    env must be in ``mask`` when ``state`` is None). Returns a new state; ``state`` is left
    as it was, unless ``in_place``: then the new episodes' rows are written into ``state``'s
    own arrays, which the new state shares (no copies: for a caller that keeps only the
    newest state and no view of its arrays it expects unchanged, as
    :class:`~uavspec.envs.core.BatchedSim`). The numbers are the same either way."""
    mask = np.asarray(mask, dtype=bool)
    n = mask.shape[0]
    if state is None and not mask.all():
        raise ValueError("the first initial state must reset every env (mask all true)")
    m = int(np.count_nonzero(mask))
    if m == 0 and state is not None:
        return state
    target, layout, starts, yaws = _spawns(world, draws, mask, m, streams.scenario)
    envs = mask.nonzero()[0]  # integer rows: cheaper to assign through than the mask
    dynamics, actions, obstacles, accelerations = [], [], [], []
    for g, group in enumerate(world.groups):
        rows = envs if group.size == 1 else np.repeat(mask, group.size).nonzero()[0]
        if group.size == 1:
            start, yaw = starts[group.indices[0]], yaws[group.indices[0]]
        else:
            start = np.stack([starts[i] for i in group.indices], axis=1).reshape(-1, 3)
            yaw = np.stack([yaws[i] for i in group.indices], axis=1).reshape(-1)
        fresh = group.dynamics.initial_state(start, yaw)
        if PLANT_SCALE in fresh:  # this episode's airframe factors
            fresh[PLANT_SCALE] = _plant(draws, group.indices, mask)
        old = None if state is None else state.dynamics[g]
        width = n * group.size
        dynamics.append(
            {
                k: _assign(None if old is None else old[k], rows, v, width, in_place)
                for k, v in fresh.items()
            }
        )
        previous = None if state is None else state.action[g]
        actions.append(_filled(previous, rows, (width, group.width), in_place=in_place))
        if world.accelerations:
            moved = None if state is None or not state.acceleration else state.acceleration[g]
            accelerations.append(_filled(moved, rows, (width, 3), in_place=in_place))
    if state is not None and world.obstacle_widths == (0, 0, 0):
        world_obstacles = state.world_obstacles  # empty in every env: nothing to replace
        obstacles = list(state.obstacles)
    else:
        old_obstacles = None if state is None else state.world_obstacles
        world_obstacles = _replace_rows(old_obstacles, mask, layout, in_place)
        for group in world.groups:  # each row its env's (shared with world_obstacles at M_g = 1)
            size = group.size
            every = np.repeat(np.arange(n), size)
            obstacles.append(world_obstacles if size == 1 else world_obstacles.take(every))
    wind_cfg = world.spec.scenario.wind
    values = draws.values
    if state is not None and not any(p in draws.random for p in _WIND_PATHS):
        wind = state.wind  # given by numbers: every env's the same as before
    else:
        wind = WindParams.from_values(wind_cfg, *(values[p].copy() for p in _WIND_PATHS))
    old_gust = None if state is None else state.gust
    if wind.gusty:
        drawn = wind_init(wind.take(mask), m, streams.wind)
        gust = _assign(old_gust, envs, drawn, n, in_place)
    else:  # no draws: the gusts start at zero
        gust = _filled(old_gust, envs, (n, 3), in_place=in_place)
    points = visited = new = None
    poi = world.spec.scenario.points
    if poi is not None:  # drawn last: the other draws of the scenario stream are as without
        params = spawn_parameters(draws.values, mask)
        fresh_points = sample_points(poi, world.spec.scenario.world, m, streams.scenario, params)
        old_points = None if state is None else state.points
        points = _assign(old_points, envs, fresh_points, n, in_place)
        old_visited = None if state is None else state.visited
        unvisited = np.zeros((m, poi.count), dtype=bool)
        visited = _assign(old_visited, envs, unvisited, n, in_place)
        old_new = None if state is None else state.new_visits
        none_new = np.zeros((m, len(world.agents), poi.count), bool)
        new = _assign(old_new, envs, none_new, n, in_place)
    old_target, old_steps = (None, None) if state is None else (state.target, state.steps)
    old_alive = None if state is None else state.alive
    return _built(  # WorldState(**these), without its __init__'s cost (a reset at N = 1)
        WorldState,
        {
            "dynamics": tuple(dynamics),
            "action": tuple(actions),
            "obstacles": tuple(obstacles),
            "target": _assign(old_target, envs, target, n, in_place),
            "world_obstacles": world_obstacles,
            "steps": _filled(old_steps, envs, (n,), np.int64, in_place=in_place),
            "gust": gust,
            "wind": wind,
            "alive": _filled(old_alive, envs, (n, len(world.agents)), bool, True, in_place),
            "acceleration": tuple(accelerations),
            "points": points,
            "visited": visited,
            "new_visits": new,
        },
    )


def _replace_rows(
    old: ObstacleArrays | None, mask: np.ndarray, new: ObstacleArrays, in_place: bool = False
) -> ObstacleArrays:
    """``old`` with the envs of ``mask`` replaced by ``new`` (a copy, or ``old`` itself
    ``in_place``; ``new`` when none)."""
    if old is None:
        return new
    if in_place:
        for name in OBSTACLE_FIELDS:
            getattr(old, name)[mask] = getattr(new, name)
        return old
    fields = {}
    for name in OBSTACLE_FIELDS:
        array = getattr(old, name).copy()
        array[mask] = getattr(new, name)
        fields[name] = array
    return ObstacleArrays(**fields)


def take_state(world: World, state: WorldState, envs: np.ndarray) -> WorldState:
    """The games ``envs`` (an int index array over N) of ``state``, as a state of their own."""
    envs = np.asarray(envs, dtype=np.int64)
    rows = [(envs[:, None] * g.size + np.arange(g.size)[None]).reshape(-1) for g in world.groups]
    return WorldState(
        dynamics=tuple(
            {k: v[r] for k, v in d.items()} for d, r in zip(state.dynamics, rows, strict=True)
        ),
        action=tuple(a[r] for a, r in zip(state.action, rows, strict=True)),
        obstacles=tuple(o.take(r) for o, r in zip(state.obstacles, rows, strict=True)),
        target=state.target[envs],
        world_obstacles=state.world_obstacles.take(envs),
        steps=state.steps[envs],
        gust=state.gust[envs],
        wind=state.wind.take(envs),
        alive=state.alive[envs],
        acceleration=tuple(a[r] for a, r in zip(state.acceleration, rows, strict=False)),
        points=None if state.points is None else state.points[envs],
        visited=None if state.visited is None else state.visited[envs],
        new_visits=None if state.new_visits is None else state.new_visits[envs],
    )


# --- step -------------------------------------------------------------------------------


def _group_action(
    group: Group,
    actions: Mapping[str, np.ndarray],
    alive: np.ndarray,
    n: int,
    goal_view: tuple[dict[str, np.ndarray], dict[str, BodyState]] | None = None,
    everyone_alive: bool = False,
) -> np.ndarray:
    """(N * M_g, A) the group's actions: clipped to [-1, 1], locked channels and dead agents
    at zero. A goal-choice group's flat actions (:mod:`uavspec.sim.goals`) become its
    dynamics' actions first, from ``goal_view`` (every body's position, every agent's body).
    ``everyone_alive``: ``alive`` (N, M) is known to be all true (nothing to zero)."""
    width = group.width
    parts = []
    for name, i in zip(group.agents, group.indices, strict=True):
        if name not in actions:
            raise KeyError(f"no action for agent {name!r}; actions must name every agent")
        a = np.asarray(actions[name], dtype=np.float64).reshape(n, -1)
        if group.goal_choice is not None and goal_view is not None:
            positions, own = goal_view
            if not everyone_alive and not alive[:, i].all():
                a = a.copy()
                a[~alive[:, i]] = 0.0  # the dead hold goal 0 (their action is ignored)
            body = own[name]
            a = dynamics_action(
                group.goal_choice, group.dynamics.action_names, a, body.position,
                quat_yaw(body.attitude), positions, name,
            )  # fmt: skip
        a = clip(a, -1.0, 1.0)  # np.clip's numbers, without its wrapper (a fresh array)
        if a.shape[1] != width:
            raise ValueError(f"action of {name!r} must have shape (N, {width}), but got {a.shape}")
        if group.any_locked:
            a[:, group.locked] = 0.0
        if not everyone_alive and not alive[:, i].all():
            a[~alive[:, i]] = 0.0  # a is this function's own array
        parts.append(a)
    return parts[0] if group.size == 1 else np.stack(parts, axis=1).reshape(n * group.size, -1)


def transition(
    world: World, state: WorldState, actions: Mapping[str, np.ndarray], streams: Streams
) -> tuple[WorldState, tuple[np.ndarray, ...]]:
    """Advance every game one decision (``action_repeat`` physics steps) with ``actions``
    (agent name -> (N, A) in [-1, 1]). Returns the new state and, per group, the path flown:
    (R + 1, N * M_g, 3) positions at the start and after each physics step (dead agents stay
    where they are)."""
    if not world.agent_set.issuperset(actions):
        unknown = sorted(set(actions) - world.agent_set)
        raise KeyError(f"actions for unknown agents {unknown}; agents: {', '.join(world.agents)}")
    n, physics = state.steps.shape[0], world.spec.scenario.physics
    gust, wind = state.gust, state.wind
    winds = np.empty((physics.action_repeat, n, 3))
    if not wind.gusty and not np.count_nonzero(gust):
        # no draws, and zero gusts stay zero (their signs too): wind_step's and air_velocity's
        # numbers at every physics step, computed once
        gust = gust * math.exp(-physics.dt / wind.gust_tau)
        np.add(wind.mean, gust, out=winds[0])
        winds[1:] = winds[0]
    else:
        for k in range(physics.action_repeat):  # the wind has its own stream: drawn first
            gust = wind_step(gust, wind, physics.dt, streams.wind)
            winds[k] = air_velocity(wind, gust)
    dynamics, applied, paths, accelerations = [], [], [], []
    period = physics.dt * physics.action_repeat
    goal_view = None
    if world.goal_choice:
        own = bodies(world, state)
        positions = {name: body.position for name, body in own.items()}
        positions[TARGET] = state.target
        goal_view = (positions, own)
    everyone_alive = state.everyone_alive  # cached: transition's states keep it
    for g, group in enumerate(world.groups):
        action = _group_action(group, actions, state.alive, n, goal_view, everyone_alive)
        old = state.dynamics[g]
        start = group.dynamics.position(old)
        wind_rows = winds if group.size == 1 else np.repeat(winds, group.size, axis=1)
        new, flown = group.dynamics.step_path(old, action, wind_rows, physics.dt)
        if not everyone_alive:
            alive = (
                state.alive[:, group.indices[0]]
                if group.size == 1
                else state.alive[:, list(group.indices)].reshape(-1)
            )
            if not alive.all():  # the dead are frozen where they died
                new, flown = _frozen(new, old, flown, start, ~alive)
        if world.accelerations:
            accelerations.append((new["velocity"] - old["velocity"]) / period)
        dynamics.append(new)
        applied.append(action)
        paths.append(np.concatenate([start[None], flown]))
    after = _stepped(
        state, tuple(dynamics), tuple(applied), state.steps + 1, gust, tuple(accelerations)
    )
    poi = world.spec.scenario.points
    if poi is not None and state.points is not None and state.visited is not None:
        by_agent = _agent_paths(world, paths, n)
        visits = new_visits(poi, by_agent, state.alive, state.points, state.visited)
        after = replace(after, visited=state.visited | visits.any(axis=1), new_visits=visits)
    return after, tuple(paths)


def _stepped(
    state: WorldState,
    dynamics: tuple[State, ...],
    action: tuple[np.ndarray, ...],
    steps: np.ndarray,
    gust: np.ndarray,
    acceleration: tuple[np.ndarray, ...],
) -> WorldState:
    """``replace(state, dynamics=..., action=..., steps=..., gust=..., acceleration=...)``
    (:func:`_built`; ``alive`` is kept, and with it a cached
    :attr:`~WorldState.everyone_alive`)."""
    values = dict(state.__dict__)
    values["dynamics"] = dynamics
    values["action"] = action
    values["steps"] = steps
    values["gust"] = gust
    values["acceleration"] = acceleration
    return _built(WorldState, values)


_STATE_FIELDS = tuple(f.name for f in dataclass_fields(WorldState))


def with_alive(state: WorldState, alive: np.ndarray) -> WorldState:
    """``replace(state, alive=alive)`` (:func:`_built`: the fields only, no cached property
    of the old ``alive``)."""
    values = {name: state.__dict__[name] for name in _STATE_FIELDS}
    values["alive"] = alive
    return _built(WorldState, values)


def _agent_paths(world: World, paths: Sequence[np.ndarray], n: int) -> list[np.ndarray]:
    """Each agent's (R + 1, N, 3) path, in scenario order, from the groups' paths."""
    out: list[np.ndarray] = [np.empty(0)] * len(world.agents)
    for group, path in zip(world.groups, paths, strict=True):
        for k, i in enumerate(group.indices):
            out[i] = path if group.size == 1 else path[:, group.rows(n, k)]
    return out


def _frozen(
    new: State, old: State, flown: np.ndarray, start: np.ndarray, dead: np.ndarray
) -> tuple[State, np.ndarray]:
    """``new`` and the path ``flown`` with the ``dead`` rows kept as they were (copies)."""
    rows = dead.nonzero()[0]
    kept = {}
    for k, v in new.items():
        if _jit.backend() == "numba" and v.dtype == np.float64 and v.ndim in (1, 2):
            two = v.reshape(v.shape[0], -1)
            both = np.ascontiguousarray(two), np.ascontiguousarray(old[k].reshape(two.shape))
            kept[k] = _rows_kernel.keep_rows(*both, rows).reshape(v.shape)
        else:
            v = v.copy()
            v[rows] = old[k][rows]
            kept[k] = v
    if _jit.backend() == "numba" and flown.dtype == np.float64:
        path = np.ascontiguousarray(flown)
        return kept, _rows_kernel.keep_path_rows(path, np.ascontiguousarray(start), rows)
    flown = flown.copy()
    flown[:, rows] = start[rows]
    return kept, flown


# --- views ------------------------------------------------------------------------------


def _by_agent(world: World, rows: Sequence[BodyState], n: int) -> dict[str, BodyState]:
    """Agent name -> its (N,) body, from each group's (N * M_g,) row bodies."""
    out: dict[str, BodyState] = {}
    for group, body in zip(world.groups, rows, strict=True):
        for k, name in enumerate(group.agents):
            out[name] = body if group.size == 1 else take_body(body, group.rows(n, k))
    return out


def _row_body(
    world: World,
    state: WorldState,
    g: int,
    previous: Sequence[Frame] | None = None,
    changed: np.ndarray | None = None,
) -> BodyState:
    """The bodies of group ``g``'s ``N * M_g`` rows, with their accelerations where the world
    carries them (of the ``changed`` envs only, given ``previous``: :func:`frames_of`)."""
    group = world.groups[g]
    if previous is None or changed is None:
        body = group.dynamics.body(state.dynamics[g])
    else:
        size = group.size
        envs = (changed if size == 1 else np.repeat(changed, size)).nonzero()[0]
        body = group.dynamics.body_rows(state.dynamics[g], previous[g].body, envs)
    if not world.accelerations:
        return body
    return _with_acceleration(body, _acceleration(state, g, body))


def bodies(world: World, state: WorldState) -> dict[str, BodyState]:
    """Agent name -> its (N,) body in every env (with its acceleration, as the frames)."""
    rows = [_row_body(world, state, g) for g in range(len(world.groups))]
    return _by_agent(world, rows, state.num_envs)


def frames_of(
    world: World,
    state: WorldState,
    previous: Sequence[Frame] | None = None,
    changed: np.ndarray | None = None,
) -> tuple[Frame, ...]:
    """Per group, the frame of its ``N * M_g`` rows; ``others`` holds every agent's body in
    the row's env (what relative sensors read). ``previous``: the frames of a state equal to
    ``state`` but in the envs where ``changed`` (N,) holds (before a reset of them); then only
    those envs' bodies are derived again (:meth:`Dynamics.body_rows`, the same numbers)."""
    if len(world.agents) == 1 and state.points is None:  # the one-agent simulator's frame
        body = _row_body(world, state, 0, previous, changed)
        return (
            _built(Frame, {**_FRAME_DEFAULTS, "body": body, "target": state.target,
                           "obstacles": state.obstacles[0], "action": state.action[0],
                           "step": state.steps}),
        )  # fmt: skip
    n = state.num_envs
    rows = [_row_body(world, state, g, previous, changed) for g in range(len(world.groups))]
    everyone = _by_agent(world, rows, n) if len(world.agents) > 1 else None
    frames = []
    for g, group in enumerate(world.groups):
        size = group.size
        others = None
        if everyone is not None and size == 1:
            others = dict(everyone)
        elif everyone is not None:
            env = np.repeat(np.arange(n), size)
            others = {k: take_body(v, env) for k, v in everyone.items()}
        points = visited = anyone = own = None
        if state.points is not None:
            points, visited, anyone, own = _point_fields(group, state)
        frame = _built(  # Frame(**these), without its __init__'s cost
            Frame,
            {
                "body": rows[g],
                "target": state.target if size == 1 else np.repeat(state.target, size, axis=0),
                "obstacles": state.obstacles[g],
                "action": state.action[g],
                "step": state.steps if size == 1 else np.repeat(state.steps, size),
                "others": others,
                "end_code": None,
                "points": points,
                "visited": visited,
                "new_points": anyone,
                "own_new_points": own,
            },
        )
        frames.append(frame)
    return tuple(frames)


def _with_acceleration(body: BodyState, acceleration: np.ndarray) -> BodyState:
    """``body`` with its ``acceleration`` (``dataclasses.replace`` without its cost)."""
    return BodyState(
        body.position, body.velocity, body.attitude, body.angular_velocity, acceleration
    )


def _point_fields(
    group: Group, state: WorldState
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The group's rows' points of interest, visited flags and counts of new visits (by
    anyone, by the row's agent)."""
    assert state.points is not None and state.visited is not None
    assert state.new_visits is not None
    size = group.size
    new = state.new_visits  # (N, M, K)
    own = new[:, list(group.indices)].sum(axis=2).reshape(-1)  # env-major rows
    anyone = new.any(axis=1).sum(axis=1)

    def rows(x: np.ndarray) -> np.ndarray:
        return x if size == 1 else np.repeat(x, size, axis=0)

    return rows(state.points), rows(state.visited), rows(anyone), own


def _acceleration(state: WorldState, g: int, body: BodyState) -> np.ndarray:
    """Group ``g``'s rows' acceleration over the last decision (0 before the first)."""
    if len(state.acceleration) > g:
        return state.acceleration[g]
    return np.zeros_like(body.velocity)


def agent_frame(group: Group, frame: Frame, k: int) -> Frame:
    """The (N,) frame of the group's agent ``k`` (the group's frame itself when M_g = 1)."""
    if group.size == 1:
        return frame
    rows = group.rows(frame.target.shape[0] // group.size, k)
    return take_frame(frame, rows)


def agent_events(group: Group, events: Events, k: int) -> Events:
    """The (N,) events of the group's agent ``k``."""
    if group.size == 1:
        return events
    rows = group.rows(events.success.shape[0] // group.size, k)
    return Events(**{f: getattr(events, f)[rows] for f in Events.__dataclass_fields__})


# --- end of a step ----------------------------------------------------------------------


def _agent_columns(world: World, per_group: Sequence[np.ndarray], n: int) -> np.ndarray:
    """(N, M) in scenario order from per-group (N * M_g,) row arrays."""
    out = np.zeros((n, len(world.agents)), dtype=per_group[0].dtype)
    for group, values in zip(world.groups, per_group, strict=True):
        if group.size == 1:
            out[:, group.indices[0]] = values
        else:
            out[:, list(group.indices)] = values.reshape(n, group.size)
    return out


def events_of(
    world: World, frames: Sequence[Frame], paths: Sequence[np.ndarray]
) -> tuple[Events, ...]:
    """Per group, the one-agent events of its rows (what :func:`terminal` starts from): all a
    world of one agent and no outcomes decides."""
    termination, groups = world.spec.termination, world.groups
    if len(groups) == 1:  # one group (the one-agent simulator's every step): no generator
        return (detect_events(frames[0], groups[0].scene, termination, paths[0]),)
    return tuple(
        detect_events(frame, group.scene, termination, path)
        for group, frame, path in zip(groups, frames, paths, strict=True)
    )


def terminal(
    world: World, state: WorldState, frames: Sequence[Frame], paths: Sequence[np.ndarray]
) -> Terminal:
    """The events of every agent (the one-agent rules, on its rows, :func:`events_of`), then
    the game outcomes of :attr:`World.outcomes` in order, for ``state`` just stepped to
    (``frames`` its frames, ``paths`` the paths flown). ``state.alive`` is who was alive
    during the step."""
    n, spec = state.num_envs, world.spec
    events = events_of(world, frames, paths)
    own_end = _agent_columns(world, [e.terminated for e in events], n)
    code, collided = _fired(world, state, paths)
    timeout = state.steps >= spec.termination.max_steps
    terminated, truncated, left, outcome, winner = _decided(
        world, own_end, state.alive, code, timeout
    )
    return Terminal(events, terminated, truncated, left, outcome, winner, collided)


def _fired(
    world: World, state: WorldState, paths: Sequence[np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """``(code (N,), collided (N, M))``: 1 + the first outcome of :attr:`World.outcomes` that
    fired (0: none) and the agents a fired ``collision`` crashed."""
    if not world.outcomes:
        n = state.num_envs
        return np.zeros(n, dtype=np.int64), np.zeros_like(state.alive)
    outcome_bodies = _outcome_bodies(world, state, paths)
    code = first_outcome(list(world.outcomes), outcome_bodies)
    return code, _collided(world, outcome_bodies, code)


Decided = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""``(terminated, truncated, left (N, M), outcome (N,) int64, winner (N,) object)``."""


def _decided(
    world: World, own_end: np.ndarray, alive: np.ndarray, code: np.ndarray, timeout: np.ndarray
) -> Decided:
    """Who the step ended and how the game stands, from each agent's own end (N, M), who was
    alive during it (N, M), the outcome ``code`` (N,) of :func:`_fired` and the episode limit
    ``timeout`` (N,): elimination, then each agent's termination or truncation, the game's
    outcome code and winner (:class:`Terminal`)."""
    if _jit.backend() != "numba":
        return _decided_numpy(world, own_end, alive, code, timeout)
    t = world.end_tables
    terminated, truncated, left, outcome, winner = _terminal_kernel.decide(
        np.ascontiguousarray(own_end), np.ascontiguousarray(alive), code, timeout,
        t.terminates, t.winner_of, t.team, t.team_winner, t.tie, t.eliminate,
    )  # fmt: skip
    return terminated, truncated, left, outcome, t.names[winner]


def _decided_numpy(
    world: World, own_end: np.ndarray, alive: np.ndarray, code: np.ndarray, timeout: np.ndarray
) -> Decided:
    """The numpy reference of :func:`_decided` (the kernel: :mod:`uavspec.sim._terminal_kernel`)."""
    k = len(world.outcomes)
    last = None
    if world.spec.termination.elimination and len(set(world.teams)) > 1:
        gone, last = elimination(alive & ~own_end, world.teams)
        code = np.where((code == 0) & gone, k + 1, code)
    terminates = np.array([False, *(o.terminates for o in world.outcomes), True])
    terminated = alive & (own_end | terminates[code][:, None])
    cut = timeout | ((code > 0) & ~terminates[code])
    truncated = alive & ~terminated & cut[:, None]
    left = alive & ~terminated & ~truncated
    survivors = _any_agent(alive & ~own_end)
    outcome = np.where(code > 0, code, np.where(~survivors, k + 2, np.where(timeout, k + 3, 0)))
    outcome = np.where(_any_agent(alive), outcome, 0)  # a game already over stays as it was
    winners = np.array(["", *(o.config.winner for o in world.outcomes), "", "", ""], dtype=object)
    winner = winners[outcome]
    if last is not None:
        winner = np.where(outcome == k + 1, last, winner)
    return terminated, truncated, left, outcome, winner


@dataclass(frozen=True)
class EndTables:
    """What the compiled end-of-step algebra reads of a world (:func:`end_tables`)."""

    terminates: np.ndarray  # (K + 2,) bool: code 0 none, 1..K the outcomes, K + 1 eliminated
    winner_of: np.ndarray  # (K + 4,) int64: each outcome code's winner, an index into names
    team: np.ndarray  # (M,) int64: each agent's team, an index into the teams in order
    team_winner: np.ndarray  # (T,) int64: each team's index into names
    tie: int  # the index of TIE in names
    names: np.ndarray  # object: "" (no winner), TIE, the teams, the outcomes' other winners
    eliminate: bool  # termination.elimination with several teams


def end_tables(world: World) -> EndTables:
    """The tables :func:`_terminal_kernel.decide` reads for ``world``."""
    teams = list(dict.fromkeys(world.teams))
    outcome_winners = [o.config.winner for o in world.outcomes]
    names = list(dict.fromkeys(["", TIE, *teams, *outcome_winners]))
    codes = ["", *outcome_winners, "", "", ""]
    return EndTables(
        terminates=np.array([False, *(o.terminates for o in world.outcomes), True]),
        winner_of=np.array([names.index(w) for w in codes], dtype=np.int64),
        team=np.array([teams.index(t) for t in world.teams], dtype=np.int64),
        team_winner=np.array([names.index(t) for t in teams], dtype=np.int64),
        tie=names.index(TIE),
        names=np.array(names, dtype=object),
        eliminate=world.spec.termination.elimination and len(teams) > 1,
    )


def end_codes(world: World, end: Terminal) -> np.ndarray:
    """(N, M) how the step ``end`` ended the game for each agent, as an index into
    :data:`~uavspec.sim.types.END_CODES` (0 where the agent's episode goes on): crashed (its
    own crash or exit, a collision, or a ``below_height`` or ``in_zone`` outcome naming it),
    won, lost, or
    tie (a tie, the time limit, or no winner)."""
    ended = end.terminated | end.truncated
    crashed = _agent_columns(
        world, [e.crash_ground | e.crash_obstacle | e.out_of_bounds for e in end.events],
        end.outcome.shape[0],
    ) | end.collided  # fmt: skip
    for j, outcome in enumerate(world.outcomes):
        body = getattr(outcome.config, "body", None)
        kind = getattr(outcome.config, "kind", None)
        if kind in ("below_height", "in_zone") and body in world.agents:
            crashed[:, world.agents.index(body)] |= end.outcome == j + 1
    teams = np.array(world.teams, dtype=object)
    winner = end.winner[:, None]
    won = winner == teams[None, :]
    lost = (winner != "") & (winner != TIE) & ~won
    code = np.where(crashed, 1, np.where(won, 2, np.where(lost, 3, 4)))
    return np.where(ended, code, 0).astype(np.int64)


def _collided(world: World, bodies: Bodies, code: np.ndarray) -> np.ndarray:
    """(N, M) the agents a fired ``collision`` outcome (the game's, ``code``) crashed."""
    out = np.zeros((code.shape[0], len(world.agents)), dtype=bool)
    for j, outcome in enumerate(world.outcomes):
        for name, hit in outcome.crashed(bodies).items():
            i = world.agents.index(name)
            out[:, i] |= hit & (code == j + 1)
    return out


def _outcome_bodies(world: World, state: WorldState, paths: Sequence[np.ndarray]) -> Bodies:
    n = state.num_envs
    body_paths: dict[str, np.ndarray] = {TARGET: state.target[None]}
    live: dict[str, np.ndarray] = {TARGET: np.ones(n, dtype=bool)}
    for group, path in zip(world.groups, paths, strict=True):
        for k, (name, i) in enumerate(zip(group.agents, group.indices, strict=True)):
            body_paths[name] = path if group.size == 1 else path[:, group.rows(n, k)]
            live[name] = state.alive[:, i]
    return Bodies(
        paths=body_paths,
        alive=live,
        step=state.steps,
        ground=world.groups[0].scene.ground,
        max_steps=world.spec.termination.max_steps,
        teams=world.team_members,
        visited=state.visited,
        zones=world.groups[0].scene.zones,
    )


def _team_members(world: World) -> dict[str, tuple[str, ...]]:
    """Team name -> its agents' names, in scenario order."""
    out: dict[str, tuple[str, ...]] = {}
    for name, team in zip(world.agents, world.teams, strict=True):
        out[team] = (*out.get(team, ()), name)
    return out


__all__ = [
    "ALL_ENDED",
    "CRASH_AGENT",
    "ELIMINATED",
    "GAME_EVENTS",
    "RUNNING",
    "TIMEOUT",
    "Draws",
    "Group",
    "Streams",
    "Terminal",
    "World",
    "WorldState",
    "agent_events",
    "agent_frame",
    "bodies",
    "events_of",
    "frames_of",
    "initial",
    "take_state",
    "terminal",
    "transition",
    "with_alive",
]
