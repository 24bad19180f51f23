"""Known-answer tests of every reward term on tiny hand-built transitions."""

from __future__ import annotations

import math
import re
import typing
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from uavspec.errors import CompatibilityError
from uavspec.rewards import REWARD_TERMS, RewardTermConfig
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import (
    BodyState,
    Events,
    Frame,
    GameResult,
    ObstacleArrays,
    SceneInfo,
    Transition,
)
from uavspec.sim.zones import ZoneGeometry, ZoneShape
from uavspec.spec.loader import load_spec

ACTIONS = ("throttle", "roll", "pitch", "yaw")
EVENT_FIELDS = (
    "success",
    "crash_ground",
    "crash_obstacle",
    "out_of_bounds",
    "timeout",
    "obstacle_trigger",
)


def make_scene(**overrides: object) -> SceneInfo:
    fields: dict[str, object] = {
        "world_shape": "box",
        "world_x": (-50.0, 50.0),
        "world_y": (-50.0, 50.0),
        "world_center": (0.0, 0.0),
        "world_radius": 50.0,
        "ground": 0.0,
        "ceiling": 40.0,
        "target_radius": 1.5,
        "trigger_margin": 1.0,
        "collision_radius": 0.25,
        "action_names": ACTIONS,
        "control_period": 0.1,
        "max_steps": 100,
    }
    fields.update(overrides)
    return SceneInfo(**fields)  # type: ignore[arg-type]


def make_frame(
    position: list[list[float]],
    target: list[list[float]] | None = None,
    action: list[list[float]] | None = None,
    step: list[int] | None = None,
    yaw: list[float] | None = None,
    velocity: list[list[float]] | None = None,
    omega: list[list[float]] | None = None,
) -> Frame:
    p = np.array(position, dtype=np.float64)
    n = p.shape[0]
    return Frame(
        body=BodyState(
            position=p,
            velocity=np.zeros((n, 3)) if velocity is None else np.array(velocity, float),
            attitude=quat_from_yaw(np.zeros(n) if yaw is None else np.array(yaw, float)),
            angular_velocity=np.zeros((n, 3)) if omega is None else np.array(omega, float),
        ),
        target=np.zeros((n, 3)) if target is None else np.array(target, float),
        obstacles=ObstacleArrays.empty(n),
        action=np.zeros((n, len(ACTIONS))) if action is None else np.array(action, float),
        step=np.zeros(n, dtype=np.int64) if step is None else np.array(step, dtype=np.int64),
    )


def make_events(n: int, **flags: list[bool]) -> Events:
    values = {f: np.array(flags.get(f, [False] * n), dtype=bool) for f in EVENT_FIELDS}
    return Events(**values)


def make_transition(
    before: Frame,
    after: Frame,
    events: Events | None = None,
    control_period: float = 0.1,
    max_steps: int = 100,
) -> Transition:
    n = after.step.shape[0]
    return Transition(before, after, events or make_events(n), control_period, max_steps)


def build(kind: str, scene: SceneInfo | None = None, **fields: object):
    cls = REWARD_TERMS.get(kind)
    return cls(cls.Config(kind=kind, **fields), scene or make_scene())


def throttle(values: list[float]) -> list[list[float]]:
    return [[v, 0.0, 0.0, 0.0] for v in values]


# --- quadrotor study terms ---------------------------------------------------------------


def test_throttle_reversal_penalises_sign_flips_above_threshold() -> None:
    before = make_frame([[0, 0, 5]] * 5, action=throttle([0.5, 0.5, -0.2, 0.3, 0.0]))
    after = make_frame([[0, 0, 5]] * 5, action=throttle([-0.4, 0.2, 0.4, -0.1, -1.0]))
    term = build("throttle_reversal", threshold=0.5)
    # flip by 0.9; no flip; flip by 0.6; flip by 0.4 (too small); from 0 is no sign change
    np.testing.assert_allclose(term(make_transition(before, after)), [-0.9, 0, -0.6, 0, 0])


def test_throttle_reversal_reads_the_named_channel() -> None:
    before = make_frame([[0, 0, 5]], action=[[0.0, 0.8, 0.0, 0.0]])
    after = make_frame([[0, 0, 5]], action=[[0.0, -0.8, 0.0, 0.0]])
    term = build("throttle_reversal", channel="roll", threshold=0.5)
    np.testing.assert_allclose(term(make_transition(before, after)), [-1.6])


@pytest.mark.parametrize("kind", ["throttle_reversal", "throttle_usage"])
def test_missing_throttle_channel_is_an_error(kind: str) -> None:
    scene = make_scene(action_names=("vx", "vy", "vz", "yaw_rate"))
    with pytest.raises(CompatibilityError, match="channel='throttle'"):
        build(kind, scene)
    with pytest.raises(CompatibilityError, match="did you mean 'vz'"):
        build(kind, scene, channel="vzz")


def test_height_alignment() -> None:
    dz = [0.0, 1.0, -1.5, 2.0, 3.0]
    after = make_frame([[0, 0, 10 + z] for z in dz], target=[[5, 5, 10]] * 5)
    term = build("height_alignment", tolerance=2.0)
    np.testing.assert_allclose(term(make_transition(after, after)), [1.0, 0.5, 0.25, 0.0, 0.0])


def test_height_deviation() -> None:
    dz = [1.0, 2.0, -3.0, 6.0, 10.0]
    after = make_frame([[0, 0, 10 + z] for z in dz], target=[[0, 0, 10]] * 5)
    term = build("height_deviation", threshold=2.0, scale=4.0)
    np.testing.assert_allclose(term(make_transition(after, after)), [0.0, 0.0, -0.25, -1.0, -1.0])


@pytest.mark.parametrize(
    ("shape", "expected"), [("abs", [-0.5, -0.2, -1.0, 0.0]), ("square", [-0.25, -0.04, -1, 0])]
)
def test_throttle_usage(shape: str, expected: list[float]) -> None:
    after = make_frame([[0, 0, 5]] * 4, action=throttle([-0.5, 0.2, 1.0, 0.0]))
    term = build("throttle_usage", shape=shape)
    np.testing.assert_allclose(term(make_transition(after, after)), expected)


def test_accumulated_rotation_from_attitude_accumulates_and_resets() -> None:
    term = build("accumulated_rotation", limit_rad=1.0)
    term.reset(2, np.ones(2, dtype=bool))
    yaw = np.array([0.0, 0.0])
    rates = np.array([0.6, -0.2])
    values = []
    for t in range(3):
        if t == 2:
            term.reset(2, np.array([True, False]))
        before = make_frame([[0, 0, 5]] * 2, yaw=list(yaw))
        yaw = yaw + rates
        after = make_frame([[0, 0, 5]] * 2, yaw=list(yaw))
        values.append(term(make_transition(before, after)))
    # totals: [0.6, 0.2] -> [1.2, 0.4] -> reset env 0 -> [0.6, 0.6]
    np.testing.assert_allclose(np.array(values), [[0, 0], [-1, 0], [0, 0]])
    np.testing.assert_allclose(term.total, [0.6, 0.6])


def test_accumulated_rotation_wraps_across_pi() -> None:
    term = build("accumulated_rotation", limit_rad=0.2)
    before = make_frame([[0, 0, 5]], yaw=[3.0])
    after = make_frame([[0, 0, 5]], yaw=[-3.0])
    np.testing.assert_allclose(term(make_transition(before, after)), [-1.0])
    np.testing.assert_allclose(term.total, [2 * math.pi - 6.0])


def test_accumulated_rotation_from_angular_velocity() -> None:
    term = build("accumulated_rotation", limit_rad=0.5, source="angular_velocity")
    frame = make_frame([[0, 0, 5]] * 2, omega=[[0, 0, 2.0], [0, 0, -3.0]])
    first = term(make_transition(frame, frame, control_period=0.1))
    second = term(make_transition(frame, frame, control_period=0.1))
    np.testing.assert_allclose(term.total, [0.4, 0.6])
    np.testing.assert_allclose(np.stack([first, second]), [[0, 0], [0, -1]])


def _distance_pair(before_d: list[float], after_d: list[float]) -> tuple[Frame, Frame]:
    before = make_frame([[d, 0, 0] for d in before_d])
    after = make_frame([[0, d, 0] for d in after_d])
    return before, after


@pytest.mark.parametrize(
    ("fields", "expected"),
    [
        ({}, [1, 0, 0, 1]),
        ({"epsilon": 0.1}, [1, 0, 0, 0]),
        ({"mode": "progress", "max_speed": 5.0}, [1, 0, 0, 0.1]),
    ],
)
def test_approach_target(fields: dict[str, object], expected: list[float]) -> None:
    before, after = _distance_pair([10, 10, 10, 10], [9, 10, 11, 9.95])
    term = build("approach_target", **fields)
    np.testing.assert_allclose(term(make_transition(before, after)), expected, atol=1e-12)


@pytest.mark.parametrize(
    ("fields", "expected"),
    [
        ({}, [0, 0, -1, -1]),
        ({"epsilon": 0.1}, [0, 0, -1, 0]),
        ({"mode": "progress", "max_speed": 5.0}, [0, 0, -1, -0.1]),
    ],
)
def test_moving_away(fields: dict[str, object], expected: list[float]) -> None:
    before, after = _distance_pair([10, 10, 10, 10], [9, 10, 11, 10.05])
    term = build("moving_away", **fields)
    np.testing.assert_allclose(term(make_transition(before, after)), expected, atol=1e-12)


def test_distance_terms_use_each_frames_own_target() -> None:
    # the target moves with the agent: the distance stays 5 m, neither approach nor retreat
    before = make_frame([[0, 0, 0]], target=[[5, 0, 0]])
    after = make_frame([[1, 0, 0]], target=[[6, 0, 0]])
    transition = make_transition(before, after)
    np.testing.assert_allclose(build("approach_target")(transition), [0.0])
    np.testing.assert_allclose(build("moving_away")(transition), [0.0])


def test_below_min_height_is_measured_from_the_ground() -> None:
    scene = make_scene(ground=2.0)
    after = make_frame([[0, 0, z] for z in [2.5, 3.0, 3.5, 1.0]])
    term = build("below_min_height", scene, min_height=1.0)
    np.testing.assert_allclose(term(make_transition(after, after)), [-1, 0, 0, -1])


def test_leave_radius_defaults_to_the_box_inscribed_disc() -> None:
    scene = make_scene(world_x=(-50.0, 50.0), world_y=(-20.0, 40.0))  # centre (0, 10), r = 30
    after = make_frame([[0, 39.9, 5], [0, 40.5, 5], [25, -10, 5], [-29, 10, 50]])
    term = build("leave_radius", scene)
    np.testing.assert_allclose(term(make_transition(after, after)), [0, -1, -1, 0])


def test_leave_radius_cylinder_world_and_explicit_values() -> None:
    scene = make_scene(world_shape="cylinder", world_center=(5.0, 5.0), world_radius=10.0)
    after = make_frame([[15.1, 5, 0], [14, 5, 0], [0, 0, 0]])
    np.testing.assert_allclose(
        build("leave_radius", scene)(make_transition(after, after)), [-1, 0, 0]
    )
    term = build("leave_radius", scene, center=(0.0, 0.0), radius=1.0)
    np.testing.assert_allclose(term(make_transition(after, after)), [-1, -1, 0])


def test_timeout_is_not_charged_on_a_terminating_step() -> None:
    after = make_frame([[0, 0, 5]] * 3)
    events = make_events(3, timeout=[True, True, False], success=[False, True, False])
    np.testing.assert_allclose(build("timeout")(make_transition(after, after, events)), [-1, 0, 0])


def test_target_reached_pays_more_when_faster() -> None:
    after = make_frame([[0, 0, 5]] * 4, step=[0, 50, 100, 30])
    events = make_events(4, success=[True, True, True, False])
    term = build("target_reached", time_bonus=2.0)
    np.testing.assert_allclose(
        term(make_transition(after, after, events, max_steps=100)), [3, 2, 1, 0]
    )


@pytest.mark.parametrize(
    ("kind", "field"),
    [
        ("obstacle_trigger", "obstacle_trigger"),
        ("ground_collision", "crash_ground"),
        ("obstacle_collision", "crash_obstacle"),
        ("out_of_bounds", "out_of_bounds"),
    ],
)
def test_event_penalties_read_their_own_event(kind: str, field: str) -> None:
    after = make_frame([[0, 0, 5]] * 3)
    flags = {f: [True, True, True] for f in EVENT_FIELDS if f != field}
    flags[field] = [True, False, True]
    term = build(kind)
    np.testing.assert_allclose(
        term(make_transition(after, after, make_events(3, **flags))), [-1, 0, -1]
    )


# --- generic terms -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("shape", "expected"),
    [("linear", [0.0, -0.5, -2.0]), ("exponential", [1.0, math.exp(-0.5), math.exp(-2.0)])],
)
def test_distance(shape: str, expected: list[float]) -> None:
    after = make_frame([[1, 2, 3], [6, 2, 3], [1, 2, 23]], target=[[1, 2, 3]] * 3)
    term = build("distance", shape=shape, scale=10.0)
    np.testing.assert_allclose(term(make_transition(after, after)), expected)


def test_distance_default_scale_is_the_horizontal_extent() -> None:
    after = make_frame([[100.0, 100.0, 0.0]])
    term = build("distance")  # box 100 m x 100 m: extent = 100 * sqrt(2)
    np.testing.assert_allclose(term(make_transition(after, after)), [-1.0])


def test_action_magnitude() -> None:
    a = [[1, 0, 0, 0], [0.5, 0.5, 0.5, 0.5], [0, 0, 0, 0], [1, -1, 1, -1]]
    after = make_frame([[0, 0, 5]] * 4, action=a)
    np.testing.assert_allclose(
        build("action_magnitude")(make_transition(after, after)), [-0.25, -0.25, 0, -1]
    )


def test_action_rate() -> None:
    before = make_frame([[0, 0, 5]] * 3, action=[[1, 0, 0, 0], [0.2, 0.2, 0, 0], [0, 0, 0, 0]])
    after = make_frame([[0, 0, 5]] * 3, action=[[-1, 0, 0, 0], [0.2, 0.2, 0, 0], [1, 1, 0, 0]])
    np.testing.assert_allclose(build("action_rate")(make_transition(before, after)), [-1, 0, -0.5])


def test_speed() -> None:
    v = [[3, 0, 0], [0, 3, 4], [0, 0, -9]]
    after = make_frame([[0, 0, 5]] * 3, velocity=v)
    term = build("speed", limit=5.0, scale=2.0)
    np.testing.assert_allclose(term(make_transition(after, after)), [0, 0, -2])


def test_time_penalty() -> None:
    after = make_frame([[0, 0, 5]] * 2)
    np.testing.assert_allclose(build("time_penalty")(make_transition(after, after)), [-1, -1])


# --- every registered kind ---------------------------------------------------------------


def _random_transition(n: int, rng: np.random.Generator) -> Transition:
    """A random step of a game: another agent ``b`` in the frames, the bodies' accelerations,
    counts of visited points of interest and the game's outcome."""

    def frame() -> Frame:
        own = make_frame(
            position=rng.uniform(-40, 40, (n, 3)).tolist(),
            target=rng.uniform(-40, 40, (n, 3)).tolist(),
            action=rng.uniform(-1, 1, (n, len(ACTIONS))).tolist(),
            step=rng.integers(0, 100, n).tolist(),
            yaw=rng.uniform(-3, 3, n).tolist(),
            velocity=rng.normal(0, 5, (n, 3)).tolist(),
            omega=rng.normal(0, 1, (n, 3)).tolist(),
        )
        other = make_frame(position=rng.uniform(-40, 40, (n, 3)).tolist()).body
        body = replace(own.body, acceleration=rng.normal(0, 5, (n, 3)))
        counts = {"new_points": rng.integers(0, 3, n), "own_new_points": rng.integers(0, 2, n)}
        return replace(own, body=body, others={"b": other}, **counts)

    flags = {f: (rng.random(n) < 0.5).tolist() for f in EVENT_FIELDS}
    game = GameResult(
        "a",
        rng.choice(np.array(["running", "capture", "timeout"], dtype=object), n),
        rng.choice(np.array(["", "a", "b", "tie"], dtype=object), n),
        rng.random(n) < 0.5,
    )
    before, after = frame(), frame()
    return Transition(before, after, make_events(n, **flags), 0.1, 100, game)


REQUIRED: dict[str, dict[str, object]] = {
    "agent_distance": {"other": "b"},
    "axis_closing": {"between": ("self", "b")},
    "axis_distance": {"between": ("b", "target")},
    "axis_inverse_exp": {"between": ("self", "target")},
    "capture": {"outcome": "capture"},
    "formation": {"between": ("b", "target")},
    "jammer_alignment": {"between": ("b", "target")},
}
"""The fields without a default of the kinds that have some."""
SCENES: dict[str, dict[str, object]] = {
    "zone_penalty": {"zones": ZoneGeometry((ZoneShape("disc", center=(0.0, 0.0), radius=3.0),))}
}
"""Scene facts a kind needs (zone_penalty: a planar world's zones)."""


@pytest.mark.parametrize("kind", REWARD_TERMS.names())
def test_every_kind_builds_from_defaults_and_returns_finite_n_values(kind: str) -> None:
    cls = REWARD_TERMS.get(kind)
    config = cls.Config(**REQUIRED.get(kind, {}))
    assert config.model_dump()["kind"] == kind
    term = cls(config, make_scene(**SCENES.get(kind, {})))
    assert term.name == kind
    term.reset(6, np.ones(6, dtype=bool))
    rng = np.random.default_rng(0)
    for _ in range(3):
        value = term(_random_transition(6, rng))
        assert value.shape == (6,)
        assert value.dtype == np.float64
        assert np.all(np.isfinite(value))


_FORMULA = re.compile(r"``r = [^`]+``")


@pytest.mark.parametrize("kind", REWARD_TERMS.names())
def test_every_kind_gives_its_formula_and_documents_its_parameters(kind: str) -> None:
    cls = REWARD_TERMS.get(kind)
    doc = cls.__doc__ or ""
    assert _FORMULA.search(doc), f"{kind}'s docstring gives no formula ``r = ...``"
    own = set(cls.Config.model_fields) - set(RewardTermConfig.model_fields) - {"kind"}
    for field in sorted(own):
        info = cls.Config.model_fields[field]
        assert info.description, f"{kind}.{field} has no description"
        values = [str(v) for v in typing.get_args(info.annotation)]
        named = field in doc or (typing.get_origin(info.annotation) is typing.Literal and all(
            v in doc for v in values
        ))  # fmt: skip
        assert named, f"{kind}'s docstring does not say how {field!r} enters the formula"


# Table 1 / Section 2.5 of Sujecki & Frąszczak (2026), in the paper's order.
PAPER_TERMS = [
    "throttle_reversal",
    "height_alignment",
    "height_deviation",
    "throttle_usage",
    "accumulated_rotation",
    "approach_target",
    "moving_away",
    "below_min_height",
    "leave_radius",
    "timeout",
    "target_reached",
    "obstacle_trigger",
    "ground_collision",
    "obstacle_collision",
]


def test_the_quadrotor_study_spec_has_the_papers_terms_in_order() -> None:
    spec = load_spec(Path(__file__).resolve().parents[2] / "specs" / "sujecki2026" / "base.yaml")
    kinds = [str(t.kind) for t in spec.rewards.terms]  # type: ignore[attr-defined]
    # the paper's 14, then our out_of_bounds (the world has a ceiling the paper's has not)
    assert kinds == [*PAPER_TERMS, "out_of_bounds"]
    assert set(kinds) <= set(REWARD_TERMS.names())
