"""The array types every part of the simulator exchanges. Shapes lead with N, the batch of envs.

World frame: x east, y north, z up (ENU), metres. Body frame: x forward, y left, z up (FLU).
Quaternions are (w, x, y, z) and rotate body vectors into the world frame.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from functools import cached_property
from typing import Any, TypeVar

import numpy as np

from uavspec.sim.rotation import quat_to_euler, quat_yaw
from uavspec.sim.zones import ZoneGeometry

FloatArray = np.ndarray
"""A float64 array (physics) or float32 array (observations); shapes are in the docstrings."""

State = dict[str, np.ndarray]
"""Dynamics-specific state, every entry shaped (N, ...). Pure functions return a new dict."""


@dataclass(frozen=True)
class BodyState:
    """The rigid-body view of any dynamics state, what sensors, rewards and events read."""

    position: FloatArray  # (N, 3) m, world
    velocity: FloatArray  # (N, 3) m/s, world
    attitude: FloatArray  # (N, 4) unit quaternion (w, x, y, z), body -> world
    angular_velocity: FloatArray  # (N, 3) rad/s, body frame
    acceleration: FloatArray | None = None
    """(N, 3) m/s^2, world: the mean over the last decision, ``(v_t - v_{t-1}) / control
    period`` (0 after a reset); filled by the world's frames (:mod:`uavspec.sim.world`)."""


BOX_WIDTH = 8
"""Columns of a box row: centre (3), half extents (3), cos and sin of the yaw."""


def oriented_boxes(boxes: np.ndarray) -> np.ndarray:
    """``boxes`` (..., 8) as they are, or axis-aligned ``(..., 6)`` rows with ``cos yaw = 1``
    and ``sin yaw = 0`` appended (the geometry's entry points accept both)."""
    boxes = np.asarray(boxes, dtype=np.float64)
    if boxes.shape[-1] == BOX_WIDTH:
        return boxes
    if boxes.shape[-1] != 6:
        raise ValueError(f"boxes must have 6 or 8 columns, but got shape {boxes.shape}")
    turn = np.zeros((*boxes.shape[:-1], 2))
    turn[..., 0] = 1.0
    return np.concatenate([boxes, turn], axis=-1)


def box_frame(x: np.ndarray, y: np.ndarray, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World offsets ``(x, y)`` from box centres turned into the boxes' own frames (rotated by
    ``-yaw``): ``(c x + s y, -s x + c y)`` with ``c, s = boxes[..., 6], boxes[..., 7]``
    (broadcast). At ``yaw = 0`` the offsets come back bit for bit (up to the sign of a zero)."""
    c, s = boxes[..., 6], boxes[..., 7]
    return c * x + s * y, c * y - s * x


def box_footprint(boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Half extents along world x and y of the boxes' horizontal bounding rectangles:
    ``(|c| hx + |s| hy, |s| hx + |c| hy)``; the half extents themselves at ``yaw = 0``."""
    c, s = np.abs(boxes[..., 6]), np.abs(boxes[..., 7])
    hx, hy = boxes[..., 3], boxes[..., 4]
    return c * hx + s * hy, s * hx + c * hy


_T = TypeVar("_T")


def _built(cls: type[_T], values: dict[str, Any]) -> _T:
    """An instance of the frozen dataclass ``cls`` whose ``__dict__`` is ``values`` (every
    field by name): what ``cls(**values)`` makes, for the step's hot path (a frozen
    dataclass's ``__init__`` sets each field through ``object.__setattr__``, which costs more
    than the rest of a one-agent frame; the classes it builds have no ``__post_init__``)."""
    out = object.__new__(cls)
    object.__setattr__(out, "__dict__", values)
    return out


def take_rows(x: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``x[rows]`` (N, ...) of an int or bool index over N: an int array through
    ``ndarray.take`` (the same array, at a third of numpy's cost of fancy indexing)."""
    if isinstance(rows, np.ndarray) and rows.dtype.kind in "iu":
        return x.take(rows, axis=0)
    return x[rows]


def take_body(body: BodyState, rows: np.ndarray) -> BodyState:
    """The bodies of the rows ``rows`` (an int or bool index over N)."""
    if isinstance(rows, np.ndarray) and rows.dtype.kind in "iu":  # take_rows, inlined
        acceleration = body.acceleration
        return _built(
            BodyState,
            {
                "position": body.position.take(rows, axis=0),
                "velocity": body.velocity.take(rows, axis=0),
                "attitude": body.attitude.take(rows, axis=0),
                "angular_velocity": body.angular_velocity.take(rows, axis=0),
                "acceleration": None if acceleration is None else acceleration.take(rows, axis=0),
            },
        )
    acceleration = None if body.acceleration is None else take_rows(body.acceleration, rows)
    return BodyState(
        take_rows(body.position, rows),
        take_rows(body.velocity, rows),
        take_rows(body.attitude, rows),
        take_rows(body.angular_velocity, rows),
        acceleration,
    )


@dataclass(frozen=True)
class ObstacleArrays:
    """Every env's obstacles, padded to a common count; ``*_mask`` marks the real ones.

    cylinders: (N, C, 4) = (x, y, radius, height), standing on the ground plane.
    boxes:     (N, B, 8) = (cx, cy, cz, half_x, half_y, half_z, cos yaw, sin yaw): the box's
               own x axis points at ``yaw`` from the world's x, about the vertical (``yaw = 0``:
               axis-aligned). :func:`oriented_boxes` accepts the axis-aligned (N, B, 6) form.
    spheres:   (N, S, 4) = (cx, cy, cz, radius).
    """

    cylinders: FloatArray
    cylinder_mask: np.ndarray
    boxes: FloatArray
    box_mask: np.ndarray
    spheres: FloatArray
    sphere_mask: np.ndarray

    @staticmethod
    def empty(n: int) -> ObstacleArrays:
        return ObstacleArrays(
            cylinders=np.zeros((n, 0, 4)),
            cylinder_mask=np.zeros((n, 0), dtype=bool),
            boxes=np.zeros((n, 0, BOX_WIDTH)),
            box_mask=np.zeros((n, 0), dtype=bool),
            spheres=np.zeros((n, 0, 4)),
            sphere_mask=np.zeros((n, 0), dtype=bool),
        )

    def take(self, index: np.ndarray) -> ObstacleArrays:
        """The obstacles of the envs selected by ``index`` (an int or bool index over N)."""
        if isinstance(index, np.ndarray) and index.dtype.kind in "iu":  # take_rows, inlined
            return _built(
                ObstacleArrays,
                {name: getattr(self, name).take(index, axis=0) for name in _OBSTACLE_FIELDS},
            )
        return ObstacleArrays(
            take_rows(self.cylinders, index),
            take_rows(self.cylinder_mask, index),
            take_rows(self.boxes, index),
            take_rows(self.box_mask, index),
            take_rows(self.spheres, index),
            take_rows(self.sphere_mask, index),
        )


_OBSTACLE_FIELDS = ("cylinders", "cylinder_mask", "boxes", "box_mask", "spheres", "sphere_mask")


@dataclass(frozen=True)
class Frame:
    """Everything observable or scorable about one instant, for N envs (one agent each).

    ``action`` is the last action applied (in [-1, 1], after axis locks), zeros after reset.
    ``step`` counts decision steps since reset; ``elapsed`` is ``step * control_period``.

    Quantities several readers derive (the Euler angles, the distance to the target) are
    computed on first use and kept with the frame, whose arrays are never written in place.

    ``others`` (several agents only, :mod:`uavspec.sim.world`): agent name -> that agent's
    body in the same env, row for row with ``body`` (what relative sensors read); ``None`` in
    the one-agent simulator.

    ``points`` (games with ``scenario.points``): (N, K, 3) the points of interest [m] of the
    row's env, ``visited`` (N, K) bool whether each was visited this episode, and
    ``new_points`` / ``own_new_points`` (N,) how many were first visited on the step that led
    to this frame, by any agent / by the row's agent; ``None`` without points.

    ``end_code`` (several agents only): (N,) int64 how the game ended for the row's agent on
    the step that led to this frame (:data:`END_CODES`: 0 while it goes on); ``None`` in the
    one-agent simulator and in frames no step led to (after a reset: 0).
    """

    body: BodyState
    target: FloatArray  # (N, 3) m, world
    obstacles: ObstacleArrays
    action: FloatArray  # (N, A)
    step: np.ndarray  # (N,) int64
    others: Mapping[str, BodyState] | None = None
    end_code: np.ndarray | None = None
    points: np.ndarray | None = None
    visited: np.ndarray | None = None
    new_points: np.ndarray | None = None
    own_new_points: np.ndarray | None = None

    @cached_property
    def euler(self) -> FloatArray:
        """(N, 3) roll, pitch, yaw [rad] of the body attitude (ZYX, :func:`quat_to_euler`)."""
        return quat_to_euler(self.body.attitude)

    @cached_property
    def yaw(self) -> FloatArray:
        """(N,) yaw [rad] of the body attitude, ``euler[:, 2]`` without roll and pitch."""
        return quat_yaw(self.body.attitude)

    @cached_property
    def target_distance(self) -> FloatArray:
        """(N,) Euclidean distance ``|p - target|`` [m] of each env's body to its target."""
        offset = self.body.position - self.target
        # np.linalg.norm(offset, axis=1)'s numbers (its sum of squares), without its wrapper
        return np.sqrt(np.add.reduce(offset * offset, axis=1))


END_CODES: tuple[str, ...] = ("running", "crashed", "won", "lost", "tie")
"""How a game ended for one agent (:attr:`Frame.end_code`): its index here. ``crashed``: the
agent itself crashed, left the world, fell below a ``below_height`` outcome or entered a zone
of an ``in_zone`` outcome that names it; ``won`` / ``lost``: its team won / another team won; ``tie``: a tie, the time limit, or every
agent out of play without a winner. The order is Chen et al. (2024)'s state 13 (1 crashed,
2 success, 3 fail, 4 overtime)."""


# Outcome codes, shared by events, info["outcome"] and evaluation tables.
OUTCOMES: tuple[str, ...] = (
    "running",
    "success",
    "crash_ground",
    "crash_obstacle",
    "out_of_bounds",
    "timeout",
)


@dataclass(frozen=True)
class Events:
    """What happened on the last decision step, each (N,) bool.

    ``obstacle_trigger`` fires inside an obstacle's proximity zone without touching it;
    it never terminates. ``timeout`` truncates; the others terminate. ``terminated`` and
    ``truncated`` are derived on first use and kept (the arrays are never written in place).
    """

    success: np.ndarray
    crash_ground: np.ndarray
    crash_obstacle: np.ndarray
    out_of_bounds: np.ndarray
    timeout: np.ndarray
    obstacle_trigger: np.ndarray

    @cached_property
    def terminated(self) -> np.ndarray:
        return self.success | self.crash_ground | self.crash_obstacle | self.out_of_bounds

    @cached_property
    def truncated(self) -> np.ndarray:
        return self.timeout & ~self.terminated

    def outcome_codes(self) -> np.ndarray:
        """(N,) int index into :data:`OUTCOMES`; the first event that holds wins, in order."""
        code = np.zeros(self.success.shape, dtype=np.int64)
        for i, name in reversed(list(enumerate(OUTCOMES[1:], start=1))):
            code = np.where(getattr(self, name), i, code)
        return code


@dataclass(frozen=True)
class GameResult:
    """The game's side of one decision step for one agent of N games (several agents only).

    ``team``: the agent's team. ``outcome`` (N,) object: the name of the game outcome this
    step decided (:attr:`uavspec.sim.world.World.outcome_names`), ``"running"`` where the
    game goes on. ``winner`` (N,) object: the winning team, ``"tie"``, or ``""`` (no winner:
    running, ``all_ended``, ``timeout``). ``collided`` (N,) bool: the agent crashed into
    another (a ``collision`` outcome fired).
    """

    team: str
    outcome: np.ndarray
    winner: np.ndarray
    collided: np.ndarray
    decided: np.ndarray | None = None
    """(N,) bool ``outcome != "running"`` when the game has it at hand (from the codes)."""

    @property
    def ended(self) -> np.ndarray:
        """(N,) bool: the game ended on this step."""
        if self.decided is not None:
            return self.decided
        return self.outcome != "running"


@dataclass(frozen=True)
class Transition:
    """One decision step, what a reward term sees: the frame before, the frame after, events.

    ``game``: the game's outcome for this agent (filled by the multi-agent game,
    :class:`uavspec.envs.game.BatchedGame`); ``None`` in the one-agent simulator.
    """

    before: Frame
    after: Frame
    events: Events
    control_period: float  # s between decisions
    max_steps: int
    game: GameResult | None = None


@dataclass(frozen=True)
class SceneInfo:
    """Static facts a sensor, reward term or event detector is compiled against."""

    world_shape: str  # "box", "cylinder" or "planar" (the box's x/y, every body at one height)
    world_x: tuple[float, float]  # m (box, planar)
    world_y: tuple[float, float]  # m (box, planar)
    world_center: tuple[float, float]  # m (cylinder)
    world_radius: float  # m (cylinder)
    ground: float  # m, ground plane height
    ceiling: float  # m above the ground
    target_radius: float  # m, success radius
    trigger_margin: float  # m, obstacle proximity zone
    collision_radius: float  # m, the agent's body radius
    action_names: tuple[str, ...]
    control_period: float  # s between decisions
    max_steps: int
    points: int = 0  # points of interest per episode (scenario.points), 0 without
    zones: ZoneGeometry = field(default_factory=ZoneGeometry)  # a planar world's (scenario.zones)

    def __hash__(self) -> int:
        """The hash of the fields (as the dataclass's), derived once: a scene keys caches that
        every step looks up (its fields, the zones' shapes among them, cost microseconds)."""
        cached = self.__dict__.get("_hash")
        if cached is None:
            cached = hash(tuple(getattr(self, f.name) for f in fields(self)))
            object.__setattr__(self, "_hash", cached)
        return cached

    def __getstate__(self) -> dict[str, object]:
        """The fields, without the cached hash (string hashes differ between processes)."""
        state = dict(self.__dict__)
        state.pop("_hash", None)
        return state

    @property
    def planar(self) -> bool:
        """A planar world: no ground or ceiling, x/y walls as a box's."""
        return self.world_shape == "planar"

    @property
    def horizontal_extent(self) -> float:
        """A length scale of the area [m]: its diagonal (box, planar) or diameter (cylinder)."""
        if self.world_shape != "cylinder":
            dx = self.world_x[1] - self.world_x[0]
            dy = self.world_y[1] - self.world_y[0]
            return float((dx * dx + dy * dy) ** 0.5)
        return 2.0 * self.world_radius
