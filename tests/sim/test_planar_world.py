"""Planar worlds: every body at the altitude, no ground or ceiling, x/y walls as a box's, and the
zones: a trajectory entering one ends the game as its ``in_zone`` outcome declares and is
penalised by the spec's terms (specs/planar_zones.yaml)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uavspec.envs.compiler import compile_agent
from uavspec.envs.game import BatchedGame
from uavspec.sim.events import outside_world
from uavspec.sim.spawn import sample_spawn
from uavspec.sim.world import end_codes
from uavspec.spec.loader import load_spec
from uavspec.spec.scenario import AnnulusSpawn, FixedSpawn, UniformBoxSpawn, World

SPECS = Path(__file__).resolve().parents[2] / "specs"
PLANAR = SPECS / "planar_zones.yaml"
ALTITUDE = 5000.0
STRAIGHT = np.zeros((1, 2))  # turn 0 at n_min = 1 g: no turn; the speed channel is locked


def _game(overrides: dict | None = None, n: int = 1) -> BatchedGame:
    return BatchedGame(load_spec(PLANAR, overrides, several_agents=True), n, seed=0)


def test_spawns_given_in_2d_or_without_heights_fly_at_the_altitude() -> None:
    world = World(shape="planar", x=(-100, 100), y=(-100, 100), ground=10.0, altitude=50.0)
    rng = np.random.default_rng(0)
    spawns = [
        FixedSpawn(position=(1.0, 2.0)),
        UniformBoxSpawn(low=(-5.0, -5.0), high=(5.0, 5.0)),
        AnnulusSpawn(radius=(1.0, 9.0)),
    ]
    for spawn in spawns:
        points = sample_spawn(spawn, world, 64, rng)
        assert points.shape == (64, 3)
        np.testing.assert_array_equal(points[:, 2], 60.0)  # ground + altitude
    np.testing.assert_array_equal(sample_spawn(spawns[0], world, 2, rng)[:, :2], [[1, 2], [1, 2]])


def test_every_body_stays_at_the_altitude_and_points_are_on_the_plane() -> None:
    game = _game(n=16)
    game.reset()
    assert game.state is not None and game.state.points is not None
    np.testing.assert_array_equal(game.state.points[..., 2], ALTITUDE)
    rng = np.random.default_rng(1)
    for _ in range(20):
        game.step({a: rng.uniform(-1, 1, (16, 2)) for a in game.agents})
    z = np.concatenate([d["position"][:, 2] for d in game.state.dynamics])
    np.testing.assert_array_equal(z, ALTITUDE)


def test_no_ground_or_ceiling_and_the_xy_walls_of_a_box() -> None:
    spec = load_spec(PLANAR, several_agents=True)
    scene = compile_agent(spec, 0).scene
    assert scene.planar
    high_up = np.array([[0.0, 0.0, 1e6], [0.0, 0.0, -1e6], [12001.0, 0.0, ALTITUDE]])
    np.testing.assert_array_equal(outside_world(high_up, scene), [False, False, True])


def test_leaving_x_ends_the_agents_episode_out_of_bounds() -> None:
    # aircraft_1 starts 300 m inside the east wall heading east: out within two decisions
    game = _game({
        "scenario.agents.0.spawn": {"kind": "fixed", "position": [11700, -10000]},
        "scenario.agents.0.yaw_deg": [0, 0],
    })  # fmt: skip
    game.reset()
    events = []
    for _ in range(3):
        step = game.step({a: STRAIGHT for a in game.agents})
        events.append(step.infos["aircraft_1"]["event"][0])
    assert "out_of_bounds" in events and "crash_ground" not in events


def _towards_the_sam(offset_m: float) -> BatchedGame:
    """aircraft_1 ``offset_m`` west of the SAM disc's edge (centre (-500, 5500), r 2500), heading
    east at it; aircraft_2 far south, heading west, away from everything."""
    return _game({
        "scenario.agents.0.spawn": {"kind": "fixed", "position": [-3000 - offset_m, 5500]},
        "scenario.agents.0.yaw_deg": [0, 0],
        "scenario.agents.1.spawn": {"kind": "fixed", "position": [-7000, -11000]},
        "scenario.agents.1.yaw_deg": [180, 180],
    })  # fmt: skip


def test_entering_a_zone_ends_the_game_as_declared_and_is_penalised() -> None:
    game = _towards_the_sam(500.0)  # 204 m per decision at Mach 0.6: in on the 3rd decision
    game.reset()
    outcomes, rewards, terms = [], [], []
    for _ in range(5):
        step = game.step({a: STRAIGHT for a in game.agents})
        info = step.infos["aircraft_1"]
        outcomes.append(info["outcome"][0])
        rewards.append(step.reward["aircraft_1"][0])
        terms.append({k: float(v[0]) for k, v in info["reward_terms"].items()})
        if game.done.all():
            break
    assert outcomes == ["running", "running", "shot_down_1"]
    assert step.terminated["aircraft_1"][0] and step.terminated["aircraft_2"][0]
    assert step.infos["aircraft_1"]["winner"][0] == "tie"
    # the capture term of the declared outcome pays -50 once, on the step it fires
    assert [t["shot_down_1"] for t in terms] == [0.0, 0.0, -50.0]
    # the zone penalty ramps up over the last 1500 m: 296 m then 92 m outside, then inside
    near = [t["near_zone"] for t in terms]
    np.testing.assert_allclose(near[:2], [-(1 - 296 / 1500), -(1 - 92 / 1500)], atol=0.01)
    assert near[2] == -1.0


def test_end_code_of_the_agent_shot_down_is_crashed() -> None:
    from uavspec.sim.world import frames_of, terminal, transition

    game = _towards_the_sam(100.0)
    game.reset()
    assert game.state is not None
    after, paths = transition(
        game.world, game.state, {a: STRAIGHT for a in game.agents}, game.streams
    )
    end = terminal(game.world, after, frames_of(game.world, after), paths)
    np.testing.assert_array_equal(end_codes(game.world, end), [[1, 4]])  # crashed, tie


@pytest.mark.parametrize(
    ("before", "below", "expected"), [(30, 10, "shot_down_1"), (10, 30, "running")]
)
def test_a_corner_cut_between_two_physics_steps_is_caught(
    before: float, below: float, expected: str
) -> None:
    # the no-fly polygon's corner (2000, -8000), flown at 45 deg from ``before`` m west and
    # ``below`` m south of it: both ends of every physics step (72 m east, 72 m north) lie
    # outside the zone; the path cuts its corner when before > below (a swept test sees it)
    game = _game({
        "scenario.agents.0.spawn": {"kind": "fixed", "position": [2000 - before, -8000 - below]},
        "scenario.agents.0.yaw_deg": [45, 45],
        "scenario.agents.1.spawn": {"kind": "fixed", "position": [-7000, 11000]},
        "scenario.agents.1.yaw_deg": [180, 180],
    })  # fmt: skip
    game.reset()
    step = game.step({a: STRAIGHT for a in game.agents})
    assert step.infos["aircraft_1"]["outcome"][0] == expected
    terms = step.infos["aircraft_1"]["reward_terms"]
    assert terms["shot_down_1"][0] == (-50.0 if expected != "running" else 0.0)
    assert -1.0 < terms["near_zone"][0] < -0.85  # ends about 100 m outside the zone
