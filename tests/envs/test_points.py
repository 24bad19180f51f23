"""Points of interest (``scenario.points``): drawn per env at each reset, visited by any agent
that comes within their radius on a physics step of its path; the ``points`` sensor, the
``points_visited`` term and the ``all_visited`` outcome."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from uavspec.envs.game import BatchedGame
from uavspec.envs.parallel import UavParallelEnv
from uavspec.errors import SpecError
from uavspec.spec.loader import load_spec

SEARCH = """\
name: search
seed: 2
scenario:
  world: {shape: box, x: [-40, 40], y: [-40, 40], ceiling: 20}
  target: {spawn: {kind: fixed, position: [0, 0, 19]}, radius: 0.1}
  physics: {dt: 0.05, action_repeat: 4}
  points: {count: 3, spawn: {kind: annulus, center: [0, 0], radius: [5, 20], height: [5, 5]}, radius: 1.5}
  agents:
    - name: a
      team: searchers
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 10.0, max_accel: 100.0, velocity_gain: 50.0}
      spawn: {kind: fixed, position: [0, 0, 5]}
    - name: b
      team: searchers
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 10.0, max_accel: 100.0, velocity_gain: 50.0}
      spawn: {kind: fixed, position: [0, 30, 5]}
      rewards: {terms: [{kind: points_visited, name: mine, by: self, weight: 50.0}]}
sensors:
  - {kind: points, frame: world, position_scale: 40.0}
rewards:
  terms: [{kind: points_visited, name: found, weight: 50.0}, {kind: time_penalty, weight: 1.0}]
termination: {max_steps: 200, target_success: false}
outcomes:
  - {kind: all_visited, name: searched, winner: searchers}
  - {kind: time_limit, winner: tie}
"""


def _spec(tmp_path: Path, text: str = SEARCH, overrides: dict | None = None):
    path = tmp_path / "search.yaml"
    path.write_text(text)
    return load_spec(path, overrides, several_agents=True)


def _toward(game: BatchedGame, agent: str, goal: np.ndarray) -> dict[str, np.ndarray]:
    """Full speed from ``agent`` towards ``goal`` (N, 3); the other agent holds."""
    actions = {a: np.zeros((game.num_envs, 4)) for a in game.agents}
    d = goal - game.positions()[agent]
    actions[agent][:, :3] = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-9)
    return actions


def test_points_are_drawn_per_env_inside_their_spawn_and_start_unvisited(tmp_path: Path) -> None:
    game = BatchedGame(_spec(tmp_path), 5, seed=0)
    obs = game.reset()
    points = game.state.points
    assert points.shape == (5, 3, 3)
    rho = np.linalg.norm(points[..., :2], axis=-1)
    assert np.all((rho >= 5) & (rho <= 20)) and np.all(points[..., 2] == 5)
    assert len({tuple(p.ravel()) for p in points}) == 5  # every env its own
    # the sensor: 3 x (x, y, flag), world frame / 40 m, flag 1 until visited
    start = np.array([0.0, 0.0])
    expected = np.concatenate(
        [np.concatenate([(points[:, k, :2] - start) / 40.0, np.ones((5, 1))], axis=1)
         for k in range(3)], axis=1)  # fmt: skip
    np.testing.assert_allclose(obs["a"], expected, rtol=1e-6)
    again = BatchedGame(_spec(tmp_path), 5, seed=0)
    again.reset()
    np.testing.assert_array_equal(again.state.points, points)


def test_a_visit_pays_once_and_clears_the_flag(tmp_path: Path) -> None:
    game = BatchedGame(_spec(tmp_path), 1, seed=0)
    game.reset()
    goal = game.state.points[:, 0]
    paid = []
    for _ in range(40):
        step = game.step(_toward(game, "a", goal))
        paid.append((step.reward["a"][0], step.reward["b"][0]))
        if game.state.visited[0, 0]:
            break
    assert game.state.visited[0].tolist()[0] is True
    # a's shared term pays 50 - 1 on the visit; b's own-visits term pays nothing (b held)
    assert paid[-1] == (49.0, 0.0)
    assert all(p == (-1.0, 0.0) for p in paid[:-1])
    step = game.step(_toward(game, "a", goal))  # staying on the point: no second payment
    assert step.reward["a"][0] == -1.0
    assert step.observation["a"][0, 2] == 0.0  # point 0's flag: visited


def test_a_point_flown_past_between_two_decisions_is_visited(tmp_path: Path) -> None:
    # 10 m/s and 0.2 s decisions: 2 m per decision, 0.5 m per physics step, radius 0.3 m
    spec = _spec(tmp_path, overrides={"scenario.points.radius": 0.3})
    game = BatchedGame(spec, 1, seed=0)
    game.reset()
    goal = game.state.points[:, 1]
    direction = goal - game.positions()["a"]
    far = goal + 10 * direction / np.linalg.norm(direction)  # aim beyond the point
    for _ in range(40):
        game.step(_toward(game, "a", far))
        if game.state.visited[0, 1]:
            break
    assert game.state.visited[0, 1]


def test_every_point_visited_ends_the_game_for_the_team(tmp_path: Path) -> None:
    game = BatchedGame(_spec(tmp_path), 1, seed=0)
    game.reset()
    for k in range(3):
        goal = game.state.points[:, k]
        for _ in range(60):
            step = game.step(_toward(game, "a", goal))
            if game.state.visited[0, k] or game.done.all():
                break
    assert game.done.all()
    assert step.infos["a"]["outcome"].tolist() == ["searched"]
    assert step.infos["b"]["winner"].tolist() == ["searchers"]
    obs = game.reset()
    assert not game.state.visited.any() and np.all(obs["a"][:, 2::3] == 1.0)


def test_the_parallel_api_test_passes_on_a_search_game(tmp_path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(UavParallelEnv(_spec(tmp_path)), num_cycles=50)


def test_the_points_parts_need_scenario_points_and_a_game(tmp_path: Path) -> None:
    no_points = SEARCH.replace(
        "  points: {count: 3, spawn: {kind: annulus, center: [0, 0], radius: [5, 20], "
        "height: [5, 5]}, radius: 1.5}\n",
        "",
    )
    with pytest.raises(SpecError) as caught:
        _spec(tmp_path, no_points)
    text = str(caught.value)
    for part in ("sensor 'points'", "reward term 'points_visited'", "outcome 'all_visited'"):
        assert f"{part} needs scenario.points" in text
    one = tmp_path / "one.yaml"
    quick = Path(__file__).resolve().parents[2] / "specs" / "quickstart.yaml"
    one.write_text(quick.read_text())
    poi = {"count": 2, "spawn": {"kind": "fixed", "position": [1, 1, 1]}, "radius": 1.0}
    with pytest.raises(SpecError, match="points of interest are played by the multi-agent game"):
        load_spec(one, {"scenario.points": poi})
