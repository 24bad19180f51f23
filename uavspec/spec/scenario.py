"""The scenario section: world, obstacles, target, wind and the list of agents.

Units are SI throughout: metres, seconds, m/s; angles say ``_deg`` or ``_rad`` in their name.
World frame: x east, y north, z up; the ground plane is ``z = world.ground``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from uavspec.sim.zones import ZoneGeometry, ZoneShape, polygon_problem
from uavspec.spec.base import (
    MAX_MAGNITUDE,
    Count,
    NonNegativeFloat,
    PositiveFloat,
    Range,
    Scalar,
    StrictModel,
    Vec2,
    Vec3,
)
from uavspec.spec.distributions import (
    FloatOrDist,
    NonNegativeOrDist,
    PositiveOrDist,
    SizeOrDist,
    describe,
    support,
)
from uavspec.spec.plugins import DynamicsConfig, SensorSpec
from uavspec.spec.task import Rewards


class World(StrictModel):
    """The operational area: a box or a vertical cylinder, from the ground up to a ceiling; or
    a ``planar`` world, the box's horizontal extent where every body flies at ``altitude``."""

    shape: Literal["box", "cylinder", "planar"] = Field(
        "box",
        description="Shape of the operational area: `box` and `cylinder` are 3D (ground and "
        "ceiling crashes); `planar` is the x/y rectangle of a box in the horizontal plane, "
        "every body at `altitude` (no ground or ceiling; leaving x/y is out of bounds).",
    )
    x: Range = Field((-50.0, 50.0), description="Extent along x [m] (shape: box, planar).")
    y: Range = Field((-50.0, 50.0), description="Extent along y [m] (shape: box, planar).")
    center: Vec2 = Field((0.0, 0.0), description="Cylinder axis (x, y) [m].")
    radius: PositiveFloat = Field(50.0, description="Operational radius [m] (shape: cylinder).")
    ground: Scalar = Field(0.0, description="Height of the ground plane [m].")
    ceiling: PositiveFloat = Field(
        40.0, description="Ceiling height above the ground [m] (shape: box, cylinder)."
    )
    altitude: PositiveFloat | None = Field(
        None,
        description="Height above the ground [m] at which every body of a planar world flies "
        "(spawns, the target and points given in 2D are placed there); shape: planar only, "
        "where it is required.",
        exclude_if=lambda value: value is None,  # 3D specs dump (and hash) as before
    )

    @model_validator(mode="after")
    def _planar_fields(self) -> World:
        if self.shape != "planar":
            if self.altitude is not None:
                raise ValueError(
                    f"altitude is a planar world's flight height, but got shape={self.shape!r}"
                    " (3D worlds place bodies by their spawns' heights)"
                )
            return self
        if self.altitude is None:
            raise ValueError("a planar world needs altitude: the height [m] every body flies at")
        defaults = {k: World.model_fields[k].default for k in ("ceiling", "center", "radius")}
        given = sorted(k for k, v in defaults.items() if getattr(self, k) != v)  # dumps reload
        if given:
            raise ValueError(
                f"a planar world has no {', '.join(given)} (no ceiling crash; x and y give its "
                "extent): remove them"
            )
        return self

    @property
    def is_planar(self) -> bool:
        return self.shape == "planar"

    @property
    def flight_height(self) -> float:
        """The z [m] of every body of a planar world (``ground + altitude``)."""
        if self.altitude is None:
            raise ValueError(f"a {self.shape} world has no flight height (not planar)")
        return self.ground + self.altitude

    def contains(self, point: Vec2 | Vec3, margin: float = 0.0) -> bool:
        """Whether ``point`` lies inside the area, at least ``margin`` from each wall (a planar
        world: its x and y; a 2D point: its x and y in any world)."""
        x, y = point[0], point[1]
        if len(point) == 3 and not self.is_planar:
            z = point[2]
            if not (self.ground + margin <= z <= self.ground + self.ceiling - margin):
                return False
        if self.shape != "cylinder":
            return (
                self.x[0] + margin <= x <= self.x[1] - margin
                and self.y[0] + margin <= y <= self.y[1] - margin
            )
        dx, dy = x - self.center[0], y - self.center[1]
        return bool((dx * dx + dy * dy) ** 0.5 <= self.radius - margin)


# --- spawn distributions (agents and target) -------------------------------------------


_PLANAR_2D = "; in a planar world (x, y) suffices: the height is the world's altitude"


class FixedSpawn(StrictModel):
    """Always the same point."""

    kind: Literal["fixed"] = "fixed"
    position: Vec3 | Vec2 = Field(description="Position (x, y, z) [m]" + _PLANAR_2D + ".")


class UniformBoxSpawn(StrictModel):
    """Uniform in an axis-aligned box."""

    kind: Literal["uniform_box"] = "uniform_box"
    low: Vec3 | Vec2 = Field(description="Lower corner (x, y, z) [m]" + _PLANAR_2D + ".")
    high: Vec3 | Vec2 = Field(description="Upper corner, as `low` [m].")

    @model_validator(mode="after")
    def _ordered(self) -> UniformBoxSpawn:
        if len(self.low) != len(self.high):
            raise ValueError(
                f"low and high must have the same length, but got low={self.low}, high={self.high}"
            )
        if any(lo > hi for lo, hi in zip(self.low, self.high, strict=True)):
            raise ValueError(
                f"low must be <= high on every axis, but got low={self.low}, high={self.high}"
            )
        return self


ParameterName = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
"""The name of a scenario parameter (``scenario.parameters``): a letter or ``_`` first, then
letters, digits or ``_``."""

RadiusEnd = Annotated[
    Annotated[float, Field(ge=0, le=MAX_MAGNITUDE)] | ParameterName,
    Field(union_mode="left_to_right"),
]
"""One end of an annulus radius: a number >= 0 [m], or the name of a scenario parameter
(``scenario.parameters``) whose per-env value it takes."""


class AnnulusSpawn(StrictModel):
    """Uniform in a horizontal annulus around ``center``, height from a range."""

    kind: Literal["annulus"] = "annulus"
    center: Vec2 = Field((0.0, 0.0), description="Centre (x, y) [m].")
    radius: tuple[RadiusEnd, RadiusEnd] = Field(
        description="Inner and outer radius [m]; each a number or the name of a scenario "
        "parameter (`scenario.parameters`), whose value is drawn once per env and episode and "
        "shared by every spawn naming it: `radius: [R, R]` is the circle of radius R, "
        "`radius: [0, R]` the disc inside it."
    )
    height: Range | None = Field(
        None,
        description="Height above the ground [m]; required in 3D worlds, left out in a planar "
        "world (the world's altitude).",
    )

    @model_validator(mode="after")
    def _ordered(self) -> AnnulusSpawn:
        r0, r1 = self.radius
        if isinstance(r0, float) and isinstance(r1, float) and r0 > r1:
            raise ValueError(f"radius must be [inner, outer] with inner <= outer, but got {r0, r1}")
        return self

    def names(self) -> list[str]:
        """The scenario parameters the radius names."""
        return [r for r in self.radius if isinstance(r, str)]


class PerimeterSpawn(StrictModel):
    """On the boundary of the world, ``margin`` inside it, height from a range."""

    kind: Literal["perimeter"] = "perimeter"
    margin: NonNegativeFloat = Field(2.0, description="Distance inside the boundary [m].")
    height: Range | None = Field(
        None,
        description="Height above the ground [m]; required in 3D worlds, left out in a planar "
        "world (the world's altitude).",
    )


SpawnDistribution = Annotated[
    FixedSpawn | UniformBoxSpawn | AnnulusSpawn | PerimeterSpawn, Field(discriminator="kind")
]


# --- obstacles ---------------------------------------------------------------------------

ObstacleName = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_-]*$")]
"""A fixed obstacle's name: a letter or ``_`` first, then letters, digits, ``_`` or ``-``."""

_NAME = (
    "Unique name among the fixed obstacles (letters, digits, '_', '-'; not starting with a "
    "digit), so that overrides can address it: `scenario.obstacles.fixed.<name>.<field>`; "
    "default: none (address it by index)."
)


class CylinderObstacle(StrictModel):
    """A vertical cylinder standing on the ground (a tree trunk or a mast)."""

    kind: Literal["cylinder"] = "cylinder"
    name: ObstacleName | None = Field(None, description=_NAME)
    position: Vec2 = Field(description="Axis (x, y) [m].")
    radius: SizeOrDist = Field(description="Radius [m]; a distribution: drawn per env and reset.")
    height: SizeOrDist = Field(description="Height above the ground [m]; or a distribution.")


class BoxObstacle(StrictModel):
    """A box, turned about the vertical through its centre by ``yaw_deg`` (0: axis-aligned)."""

    kind: Literal["box"] = "box"
    name: ObstacleName | None = Field(None, description=_NAME)
    center: Vec3 = Field(description="Centre [m].")
    size: tuple[SizeOrDist, SizeOrDist, SizeOrDist] = Field(
        description="Edge lengths [m] along the box's own x, y and z axes (before the yaw); "
        "each a number or a distribution (drawn per env and reset)."
    )
    yaw_deg: FloatOrDist = Field(
        0.0,
        description="Rotation about the vertical axis through the centre [deg], counter-"
        "clockwise seen from above: the box's own x axis points at yaw_deg from +x (0 = "
        "axis-aligned, 90 = size.0 along y); a number or a distribution (drawn per env and "
        "reset).",
    )


class SphereObstacle(StrictModel):
    """A sphere (a balloon, a hovering obstacle)."""

    kind: Literal["sphere"] = "sphere"
    name: ObstacleName | None = Field(None, description=_NAME)
    center: Vec3 = Field(description="Centre [m].")
    radius: SizeOrDist = Field(description="Radius [m]; a distribution: drawn per env and reset.")


FixedObstacle = Annotated[
    CylinderObstacle | BoxObstacle | SphereObstacle, Field(discriminator="kind")
]


class Obstacles(StrictModel):
    """Fixed obstacles plus a random layout of vertical cylinders (trees).

    The random layout is drawn per episode from the environment's generator, or once from
    ``layout_seed`` when it is set (a fixed, reproducible layout such as an unseen test scene).
    """

    fixed: list[FixedObstacle] = Field(
        default_factory=list,
        description="Obstacles always present; each may have a unique `name`, which overrides "
        "use in place of its index.",
    )
    count: Count | tuple[Count, Count] = Field(
        0, description="Number of random trees, or [min, max]."
    )
    radius: Range = Field((0.3, 0.6), description="Trunk radius of random trees [m].")
    height: Range = Field((6.0, 12.0), description="Height of random trees [m].")
    region_x: Range | None = Field(
        None, description="Placement region along x [m]; default: world."
    )
    region_y: Range | None = Field(
        None, description="Placement region along y [m]; default: world."
    )
    min_spacing: NonNegativeFloat = Field(2.0, description="Minimum gap between trunks [m].")
    keep_out: NonNegativeFloat = Field(
        3.0, description="No tree within this horizontal distance of a spawn or the target [m]."
    )
    layout_seed: int | None = Field(None, ge=0, description="Fix the random layout with this seed.")
    trigger_margin: NonNegativeFloat = Field(
        1.0, description="Proximity zone around each obstacle that fires `obstacle_trigger` [m]."
    )

    @model_validator(mode="after")
    def _count(self) -> Obstacles:
        lo, hi = self.count_range
        if lo < 0 or lo > hi:
            raise ValueError(
                f"count must be >= 0 or [min, max] with min <= max, but got {self.count}"
            )
        return self

    @property
    def count_range(self) -> tuple[int, int]:
        return self.count if isinstance(self.count, tuple) else (self.count, self.count)


class Target(StrictModel):
    """The point to reach; success when the agent is within ``radius`` of it."""

    spawn: SpawnDistribution = Field(description="Where the target is placed each episode.")
    radius: PositiveFloat = Field(1.5, description="Success radius [m].")


class PointsOfInterest(StrictModel):
    """Points an agent of a game visits by coming within ``radius`` of them (a search task):
    ``count`` points drawn per env at each reset from ``spawn``; a point stays visited for
    the rest of the episode, whoever visited it. Games only."""

    count: int = Field(ge=1, le=64, description="Points per episode.")
    spawn: SpawnDistribution = Field(description="Where each point is drawn, per env and reset.")
    radius: PositiveFloat = Field(description="Distance [m] within which an agent visits a point.")
    horizontal: bool = Field(
        True,
        description="Distances in the horizontal plane (planar worlds: the heights are "
        "ignored); false: in 3D.",
    )


class Wind(StrictModel):
    """A mean wind plus Ornstein-Uhlenbeck gusts, applied as air velocity to drag.

    The mean is ``constant`` plus a horizontal ``speed`` towards ``direction_deg``; speed,
    direction and gust std may be distributions, drawn per env at each reset.
    """

    constant: Vec3 = Field((0.0, 0.0, 0.0), description="Constant wind velocity [m/s].")
    speed: NonNegativeOrDist = Field(
        0.0, description="Horizontal mean wind speed added to `constant` [m/s]."
    )
    direction_deg: FloatOrDist = Field(
        0.0, description="Direction the mean wind blows towards [deg], 0 = +x, 90 = +y."
    )
    gust_std: NonNegativeOrDist = Field(0.0, description="Stationary std of gusts per axis [m/s].")
    gust_tau: PositiveFloat = Field(2.0, description="Gust correlation time [s].")


class Goal(StrictModel):
    """One named point an agent with ``goal_choice`` may fly to: a body, or the point
    ``behind`` metres behind it on the line from ``toward`` through it (a formation point)."""

    name: str = Field(description="The goal's name (a label of the discrete action).")
    body: str = Field(
        description="`target` or another agent's `name`: the goal is at this body (or behind it)."
    )
    behind: NonNegativeFloat = Field(
        0.0,
        description="Distance [m] behind `body`, away from `toward` (0: the body itself). With "
        "body: strike, toward: target, behind: 5000 it is Källström & Heintz's (2020) escort "
        "reference point.",
    )
    toward: str = Field(
        "target",
        description="The body (`target` or an agent's `name`) whose line through `body` sets "
        "which way is behind; read only with behind > 0.",
    )


class GoalChoice(StrictModel):
    """A tuple action ``Discrete(K) x Box(C)``: one of K named goal points, and the dynamics'
    channels other than ``heading`` (each in [-1, 1]). The chosen goal sets the heading channel
    at each decision, ``heading = atan2(goal - p) / pi`` from the positions at the decision's
    start, flown by the dynamics' heading autopilot (fixed_wing_planar, control: heading)."""

    goals: list[Goal] = Field(
        min_length=2, description="The K goals, in the order of the discrete action's values."
    )

    @model_validator(mode="after")
    def _unique(self) -> GoalChoice:
        names = [g.name for g in self.goals]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"goal names must be unique, but got {twice} more than once")
        return self

    @property
    def names(self) -> tuple[str, ...]:
        """The goals' names, in action order."""
        return tuple(g.name for g in self.goals)


class Agent(StrictModel):
    """One controlled aircraft. The env simulates one: several agents, or a ``team``, are a
    validation error until the simulator supports them (the fields are kept for that)."""

    name: str = Field("uav", description="Unique agent name (the PettingZoo agent id).")
    team: str | None = Field(None, description="Team name for multi-team scenarios.")
    dynamics: DynamicsConfig = Field(description="Flight dynamics model, by `kind`.")
    spawn: SpawnDistribution = Field(description="Start position distribution.")
    yaw_deg: Range = Field((0.0, 0.0), description="Initial heading range [deg], 0 = +x.")
    face_target: bool = Field(False, description="Start heading towards the target (adds yaw_deg).")
    mass_scale: PositiveOrDist = Field(
        1.0,
        description="Factor on the airframe's mass as flown (the controller keeps the nominal "
        "mass) [-]; dynamics with plant factors only (quadrotor).",
    )
    thrust_scale: PositiveOrDist = Field(
        1.0,
        description="Factor on the rotors' thrust coefficient as flown (the controller keeps "
        "the nominal) [-]; dynamics with plant factors only (quadrotor).",
    )
    sensors: list[SensorSpec] | None = Field(
        None, description="This agent's sensors; default: spec's."
    )
    rewards: Rewards | None = Field(None, description="This agent's rewards; default: spec's.")
    goal_choice: GoalChoice | None = Field(
        None,
        description="A tuple action (a goal among named points x the other channels) instead "
        "of the dynamics' Box; games only; null: the Box of the dynamics' channels.",
        exclude_if=lambda value: value is None,  # specs without it dump (and hash) as before
    )


# --- zones (planar worlds) ----------------------------------------------------------------

ZoneName = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_-]*$")]
"""A zone's name: a letter or ``_`` first, then letters, digits, ``_`` or ``-``."""


class PolygonZone(StrictModel):
    """A no-fly zone bounded by a simple polygon (convex or not, never self-intersecting)."""

    kind: Literal["polygon"] = "polygon"
    name: ZoneName = Field(description="Unique zone name (what outcomes, terms and sensors name).")
    vertices: list[Vec2] = Field(
        min_length=3,
        max_length=64,
        description="Corners (x, y) [m] in order around the boundary, either orientation; the "
        "last joins the first (do not repeat it).",
    )

    @model_validator(mode="after")
    def _simple(self) -> PolygonZone:
        problem = polygon_problem(self.vertices)
        if problem is not None:
            raise ValueError(problem)
        return self

    def shape(self) -> ZoneShape:
        return ZoneShape(self.name, vertices=tuple(self.vertices))


class DiscZone(StrictModel):
    """A circular zone (a SAM site's engagement range)."""

    kind: Literal["disc"] = "disc"
    name: ZoneName = Field(description="Unique zone name (what outcomes, terms and sensors name).")
    center: Vec2 = Field(description="Centre (x, y) [m].")
    radius: PositiveFloat = Field(description="Radius [m].")

    def shape(self) -> ZoneShape:
        return ZoneShape(self.name, center=self.center, radius=self.radius)


Zone = Annotated[PolygonZone | DiscZone, Field(discriminator="kind")]


class Physics(StrictModel):
    """Fixed-step integration: each env step applies the action for ``action_repeat`` steps."""

    dt: PositiveFloat = Field(0.02, le=0.1, description="Physics integration step [s].")
    action_repeat: int = Field(5, ge=1, le=1000, description="Physics steps per decision step.")

    @property
    def control_period(self) -> float:
        """Seconds between two decisions."""
        return self.dt * self.action_repeat


def spawn_parameters(spawn: object) -> list[str]:
    """The scenario parameters a spawn distribution reads (an annulus' named radius ends)."""
    return spawn.names() if isinstance(spawn, AnnulusSpawn) else []


class Scenario(StrictModel):
    world: World = Field(default_factory=World)
    obstacles: Obstacles = Field(default_factory=Obstacles)
    target: Target
    wind: Wind = Field(default_factory=Wind)
    points: PointsOfInterest | None = Field(
        None,
        description="Points of interest the agents of a game visit (a search task); none: no "
        "points.",
        exclude_if=lambda value: value is None,  # specs without it dump (and hash) as before
    )
    zones: list[Zone] = Field(
        default_factory=list,
        description="Named zones of a planar world (no-fly or SAM zones), each a `polygon` or "
        "a `disc`, the same in every env: what the `in_zone` outcome, the `zone_penalty` term "
        "and the `zones` sensor read. Planar worlds only.",
        exclude_if=lambda value: not value,  # specs without zones dump (and hash) as before
    )
    agents: list[Agent] = Field(
        min_length=1, description="The aircraft; exactly one until several are supported."
    )

    physics: Physics = Field(default_factory=lambda: Physics())
    parameters: dict[ParameterName, FloatOrDist] = Field(
        default_factory=dict,
        description="Named per-env scenario parameters, name -> a number or a distribution "
        "(drawn per env at each reset, from its own stream, path "
        "`scenario.parameters.<name>`). Spawns refer to one by name (an annulus' `radius: "
        "[R, R]`), so one draw per env and episode drives every spawn that names it (agents "
        "on the circle of radius R, the target inside the same R); overrides set it by path "
        "and a curriculum stage's `parameter_schedule` may draw it per episode.",
    )

    @model_validator(mode="after")
    def _known_parameters(self) -> Scenario:
        spawns = [("target.spawn", self.target.spawn)] + [
            (f"agents.{j}.spawn", a.spawn) for j, a in enumerate(self.agents)
        ]
        for where, spawn in spawns:
            for name in spawn_parameters(spawn):
                if name not in self.parameters:
                    known = ", ".join(sorted(self.parameters)) or "none"
                    raise ValueError(
                        f"{where}.radius names the scenario parameter {name!r}, which "
                        f"scenario.parameters does not define (defined: {known})"
                    )
                lo, _ = support(self.parameters[name])
                if lo < 0:
                    raise ValueError(
                        f"{where}.radius names {name!r}, which can be negative "
                        f"({describe(self.parameters[name])}); a radius must be >= 0"
                    )
        return self

    @model_validator(mode="after")
    def _unique_names(self) -> Scenario:
        for what, names in (
            ("agent", [a.name for a in self.agents]),
            ("zone", [z.name for z in self.zones]),
        ):
            dup = sorted({n for n in names if names.count(n) > 1})
            if dup:
                raise ValueError(f"{what} names must be unique, but got duplicates {dup}")
        return self

    @property
    def zone_geometry(self) -> ZoneGeometry:
        """The zones as the batched queries take them (:mod:`uavspec.sim.zones`)."""
        return ZoneGeometry(tuple(z.shape() for z in self.zones))
