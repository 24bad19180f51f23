"""Game outcomes as data: conditions on named bodies that end a game and name its winner.

Each ``kind`` is a condition on the bodies of N games (agents by name, and ``target``); an
outcome names the team that wins when it fires (``winner``), or ``tie``. The world tests the
outcomes of a spec in order after every decision step, and the first that fires decides the
game (:func:`first_outcome`). Spatial conditions are tested at the end of every physics step of
the decision (both bodies at the same instants), so a capture is not flown through between two
decisions; a condition that reads a dead agent does not fire.

Besides the spec's outcomes, :func:`elimination` ends a game of several teams when a team has
no agent left in play (``termination.elimination``, :mod:`uavspec.sim.world`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from uavspec.registry import Registry
from uavspec.sim import _jit, _outcomes_kernel
from uavspec.sim.zones import ZoneGeometry, segment_entry
from uavspec.spec.base import PositiveFloat, Scalar, StrictModel

TIE = "tie"
"""The ``winner`` of an outcome that no team wins."""


@dataclass(frozen=True)
class Bodies:
    """What outcome conditions read for N games after one decision step.

    ``paths``: body name -> (R + 1, N, 3) positions [m] at the decision's start and after
    each of its R physics steps (the target: (1, N, 3), at rest). ``alive``: name -> (N,)
    whether the body was in play during the step. ``step``: (N,) decisions since reset.
    ``teams``: team name -> its agents' names (what ``collision`` resolves a team name by).
    """

    paths: Mapping[str, np.ndarray]
    alive: Mapping[str, np.ndarray]
    step: np.ndarray
    ground: float
    max_steps: int
    teams: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    visited: np.ndarray | None = None  # (N, K) points of interest visited (scenario.points)
    zones: ZoneGeometry | None = None  # a planar world's zones (scenario.zones)


class OutcomeConfig(StrictModel):
    """Fields every outcome has; subclasses add ``kind: Literal[...]`` and their condition."""

    name: str | None = Field(None, description="Unique name in `info['outcome']`; default: kind.")
    winner: str = Field(description="The team that wins when it fires, or `tie`.")


class Outcome(ABC):
    """One condition of a game's end. ``holds`` is pure over :class:`Bodies`."""

    Config: ClassVar[type[OutcomeConfig]]
    terminates: ClassVar[bool] = True  # False: the game is truncated (a time limit)

    def __init__(self, config: OutcomeConfig) -> None:
        self.config = config

    @property
    def name(self) -> str:
        return self.config.name or str(getattr(self.config, "kind"))  # noqa: B009

    def bodies(self) -> tuple[str, ...]:
        """The body names the condition reads."""
        return ()

    @abstractmethod
    def holds(self, bodies: Bodies) -> np.ndarray:
        """(N,) bool: the condition holds during the last step (alive bodies or not)."""

    def fired(self, bodies: Bodies) -> np.ndarray:
        """(N,) bool: :meth:`holds`, where every body it reads was alive."""
        out = np.asarray(self.holds(bodies), dtype=bool)
        for name in self.bodies():
            out = out & bodies.alive[name]
        return out

    def crashed(self, bodies: Bodies) -> dict[str, np.ndarray]:
        """Agent name -> (N,) bool: the agent crashed into another one where this outcome
        fires (only ``collision`` names any)."""
        return {}


OUTCOME_KINDS: Registry[type[Outcome]] = Registry("outcome kind")


def _offsets(bodies: Bodies, between: tuple[str, str]) -> np.ndarray:
    """(R, N, 3) offsets ``b - a`` at the end of every physics step of the decision."""
    a, b = (bodies.paths[name] for name in between)
    d = b - a  # a body at rest (the target) broadcasts over the path
    return d[1:] if d.shape[0] > 1 else d


def _f64(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float64)


class ProximityConfig(OutcomeConfig):
    kind: Literal["proximity"] = "proximity"
    between: tuple[str, str] = Field(description="Two body names: agents or `target`.")
    within: PositiveFloat | tuple[PositiveFloat, PositiveFloat, PositiveFloat] = Field(
        description="A number: Euclidean distance [m]; three numbers: a bound per world axis "
        "(x, y, z) [m], all of which must hold."
    )


@OUTCOME_KINDS.register("proximity")
class Proximity(Outcome):
    """``|p_b - p_a| <= within`` (Euclidean), or ``|p_b - p_a|_i <= within_i`` on every axis
    ``i`` (per-axis), at the end of some physics step of the decision."""

    Config = ProximityConfig
    config: ProximityConfig

    def bodies(self) -> tuple[str, ...]:
        return self.config.between

    def holds(self, bodies: Bodies) -> np.ndarray:
        within = self.config.within
        if not isinstance(within, tuple) and _jit.backend() == "numba":
            a, b = (_f64(bodies.paths[name]) for name in self.config.between)
            return _outcomes_kernel.within_distance(a, b, float(within))
        d = _offsets(bodies, self.config.between)
        if isinstance(within, tuple):
            close = np.all(np.abs(d) <= np.asarray(within), axis=-1)
        else:
            close = np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2 + d[..., 2] ** 2) <= within  # |d|
        return np.any(close, axis=0)


class SeparationConfig(OutcomeConfig):
    kind: Literal["separation"] = "separation"
    between: tuple[str, str] = Field(description="Two body names: agents or `target`.")
    beyond: PositiveFloat = Field(description="Euclidean distance [m] beyond which it fires.")


@OUTCOME_KINDS.register("separation")
class Separation(Outcome):
    """``|p_b - p_a| > beyond`` at the end of some physics step of the decision."""

    Config = SeparationConfig
    config: SeparationConfig

    def bodies(self) -> tuple[str, ...]:
        return self.config.between

    def holds(self, bodies: Bodies) -> np.ndarray:
        d = _offsets(bodies, self.config.between)
        return np.any(np.linalg.norm(d, axis=-1) > self.config.beyond, axis=0)


class BelowHeightConfig(OutcomeConfig):
    kind: Literal["below_height"] = "below_height"
    body: str = Field(description="An agent's name.")
    height: Scalar = Field(description="Height above the ground [m] below which it fires.")


@OUTCOME_KINDS.register("below_height")
class BelowHeight(Outcome):
    """``z - ground < height`` at the end of some physics step of the decision."""

    Config = BelowHeightConfig
    config: BelowHeightConfig

    def bodies(self) -> tuple[str, ...]:
        return (self.config.body,)

    def holds(self, bodies: Bodies) -> np.ndarray:
        z = bodies.paths[self.config.body][1:, :, 2]
        return np.any(z - bodies.ground < self.config.height, axis=0)


class InZoneConfig(OutcomeConfig):
    kind: Literal["in_zone"] = "in_zone"
    body: str = Field(description="An agent's name: the game ends when it enters a zone.")
    zones: list[str] | None = Field(
        None, min_length=1, description="Names of `scenario.zones` it tests; default: every zone."
    )


@OUTCOME_KINDS.register("in_zone")
class InZone(Outcome):
    """The agent ``body`` is inside one of ``zones`` (``scenario.zones``, planar worlds) at some
    point of its path: a physics step's segment enters the zone, or starts in it
    (:func:`uavspec.sim.zones.segment_entry`, a swept test: no corner is flown through). The
    agent counts as crashed (shot down, its end code ``crashed``); ``winner`` names the team
    that wins (the other side, for a SAM zone)."""

    Config = InZoneConfig
    config: InZoneConfig

    def bodies(self) -> tuple[str, ...]:
        return (self.config.body,)

    def holds(self, bodies: Bodies) -> np.ndarray:
        if bodies.zones is None or len(bodies.zones) == 0:
            raise ValueError("outcome 'in_zone' needs scenario.zones (a planar world's zones)")
        path = bodies.paths[self.config.body][..., :2]  # (R + 1, N, 2)
        if path.shape[0] == 1:
            path = np.concatenate([path, path])
        r, n = path.shape[0] - 1, path.shape[1]
        entry = segment_entry(bodies.zones, path[:-1].reshape(-1, 2), path[1:].reshape(-1, 2))
        chosen = entry[:, bodies.zones.indices(self.config.zones)]
        return np.isfinite(chosen).any(axis=1).reshape(r, n).any(axis=0)


class CollisionConfig(OutcomeConfig):
    kind: Literal["collision"] = "collision"
    between: tuple[str, str] = Field(
        description="Two agents or teams (a team stands for each of its agents): every pair of "
        "an agent of the first with another agent of the second is tested."
    )
    within: PositiveFloat = Field(
        description="Euclidean distance [m] between two agents' centres at or below which "
        "they collide (e.g. the sum of their body radii); both agents crash."
    )


@OUTCOME_KINDS.register("collision")
class Collision(Outcome):
    """``|p_b - p_a| <= within`` (Euclidean) for some pair of live agents ``a`` of
    ``between[0]`` and ``b`` of ``between[1]`` (agents, or every agent of a team), at the end
    of some physics step of the decision; the agents of such pairs crash (their event is
    ``crash_agent``)."""

    Config = CollisionConfig
    config: CollisionConfig

    def pairs(self, bodies: Bodies) -> list[tuple[str, str]]:
        """The agent pairs tested, in order (an agent is never paired with itself)."""
        first, second = (bodies.teams.get(name, (name,)) for name in self.config.between)
        return [(a, b) for a in first for b in second if a != b]

    def _hits(self, bodies: Bodies) -> list[tuple[str, str, np.ndarray]]:
        out = []
        for a, b in self.pairs(bodies):
            d = np.linalg.norm(_offsets(bodies, (a, b)), axis=-1)
            out.append((a, b, np.any(d <= self.config.within, axis=0)))
        return out

    def holds(self, bodies: Bodies) -> np.ndarray:
        out = np.zeros(np.shape(bodies.step), dtype=bool)
        for _, _, close in self._hits(bodies):
            out = out | close
        return out

    def fired(self, bodies: Bodies) -> np.ndarray:
        out = np.zeros(np.shape(bodies.step), dtype=bool)
        for hit in self.crashed(bodies).values():
            out = out | hit
        return out

    def crashed(self, bodies: Bodies) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        for a, b, close in self._hits(bodies):
            hit = close & bodies.alive[a] & bodies.alive[b]
            for name in (a, b):
                out[name] = out[name] | hit if name in out else hit
        return out


class AllVisitedConfig(OutcomeConfig):
    kind: Literal["all_visited"] = "all_visited"


@OUTCOME_KINDS.register("all_visited")
class AllVisited(Outcome):
    """Every point of interest (``scenario.points``) has been visited, by any agent: the end
    of a search task."""

    Config = AllVisitedConfig
    config: AllVisitedConfig

    def holds(self, bodies: Bodies) -> np.ndarray:
        if bodies.visited is None:
            raise ValueError("outcome 'all_visited' needs scenario.points (the points to visit)")
        return np.asarray(np.all(bodies.visited, axis=1))


class TimeLimitConfig(OutcomeConfig):
    kind: Literal["time_limit"] = "time_limit"
    max_steps: int | None = Field(
        None, ge=1, description="Decision steps; default: `termination.max_steps`."
    )


@OUTCOME_KINDS.register("time_limit")
class TimeLimit(Outcome):
    """``step >= max_steps``; the game is truncated (not terminated), with a winner."""

    Config = TimeLimitConfig
    config: TimeLimitConfig
    terminates = False

    def holds(self, bodies: Bodies) -> np.ndarray:
        limit = self.config.max_steps or bodies.max_steps
        return np.asarray(bodies.step) >= limit


def build_outcomes(configs: list[OutcomeConfig]) -> list[Outcome]:
    """One outcome per config (by ``kind``); names (``name`` or ``kind``) must be unique."""
    outcomes = [OUTCOME_KINDS.get(str(getattr(c, "kind", "")))(c) for c in configs]
    names = [o.name for o in outcomes]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"outcome names must be unique, but got duplicates {dup}")
    return outcomes


def first_outcome(outcomes: list[Outcome], bodies: Bodies) -> np.ndarray:
    """(N,) int: 1 + the index of the first outcome that fires in each game, 0 where none."""
    code = np.zeros(np.shape(bodies.step), dtype=np.int64)
    for i in reversed(range(len(outcomes))):
        code = np.where(outcomes[i].fired(bodies), i + 1, code)
    return code


def elimination(in_play: np.ndarray, teams: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Whether a game ends by elimination, and who wins, for N games of M agents.

    ``in_play`` (N, M): the agent is still in play after the step (alive, and its own events
    did not end its episode); ``teams`` (M,): each agent's team. The game ends where some team
    has no agent in play while another team has one; the winner is the only team left in play,
    or ``tie`` when several are. Returns ``(ended (N,) bool, winner (N,) object)``, the winner
    ``""`` where the game does not end so.
    """
    in_play = np.asarray(in_play, bool)
    names = list(dict.fromkeys(teams))
    left = np.empty((in_play.shape[0], len(names)), dtype=bool)  # (N, T): a team in play
    count = np.zeros(in_play.shape[0], dtype=np.int64)
    for j, name in enumerate(names):  # column by column: a few agents per team
        columns = [i for i, t in enumerate(teams) if t == name]
        left[:, j] = in_play[:, columns[0]]
        for i in columns[1:]:
            left[:, j] |= in_play[:, i]
        count += left[:, j]
    ended = (count >= 1) & (count < len(names))
    winner = np.full(left.shape[0], "", dtype=object)
    if not ended.any():
        return ended, winner
    winner[ended & (count > 1)] = TIE
    alone = ended & (count == 1)
    winner[alone] = np.asarray(names, dtype=object)[left[alone].argmax(axis=1)]
    return ended, winner


__all__ = [
    "OUTCOME_KINDS",
    "TIE",
    "Bodies",
    "Collision",
    "Outcome",
    "OutcomeConfig",
    "build_outcomes",
    "elimination",
    "first_outcome",
]
