"""Replaying episode k of an evaluation gives the episode the evaluation scored."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.envs.factory import make_vec_env
from uavspec.sim.types import Frame
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec
from uavspec.study.evaluate import run_episodes
from uavspec.study.plan import PlannedScenario
from uavspec.study.replay import episode_run, replay_episode
from uavspec.study.scenarios import LAYOUT_SEED_PATH, layout_seeds

SPEC = """\
name: replay
seed: 2
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  obstacles: {count: [2, 5], radius: [0.3, 0.6], height: [3, 6], min_spacing: 1.0, keep_out: 1.5}
  target: {spawn: {kind: uniform_box, low: [2, -4, 2], high: [6, 4, 3]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 3.0}
      spawn: {kind: uniform_box, low: [-2, -2, 2], high: [0, 2, 3]}
sensors:
  - {kind: target_relative}
  - {kind: time_fraction}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
    - {kind: time_penalty, weight: 0.01}
termination: {max_steps: 40}
"""


def _act(obs: np.ndarray) -> np.ndarray:
    """Deterministic: straight towards the target (episodes of different lengths)."""
    action = np.zeros((len(obs), 4))
    action[:, :3] = np.clip(obs[:, :3] * np.array([30.0, 20.0, 30.0]), -1.0, 1.0)
    return action


@pytest.fixture(scope="module")
def spec(tmp_path_factory: pytest.TempPathFactory) -> Spec:
    path = tmp_path_factory.mktemp("replay") / "replay.yaml"
    path.write_text(SPEC)
    return load_spec(path)


def _no_draw(frame: Frame, index: int, trail: np.ndarray) -> np.ndarray:
    return np.zeros((1, 1, 3), np.uint8)


def test_every_episode_replays_as_the_evaluation_recorded_it(spec: Spec) -> None:
    rows = run_episodes(make_vec_env(spec, 3, seed=7), _act, 8).rows
    assert len({row[2] for row in rows}) > 3  # the envs of the batch reset at other steps
    for k, (outcome, ret, length, _, _) in enumerate(rows):
        replay = replay_episode(make_vec_env(spec, 3, seed=7), _act, k, _no_draw, max_frames=99)
        assert (replay.outcome, replay.length, replay.total_return) == (outcome, length, ret)
        assert len(replay.images) == length + 1  # the reset frame, then one per step


def test_the_drawn_frames_are_those_of_the_episode(spec: Spec) -> None:
    seen: list[tuple[np.ndarray, np.ndarray]] = []

    def draw(frame: Frame, index: int, trail: np.ndarray) -> np.ndarray:
        seen.append((frame.target[index].copy(), trail.copy()))
        return np.zeros((1, 1, 3), np.uint8)

    replay = replay_episode(make_vec_env(spec, 3, seed=7), _act, 4, draw, max_frames=5)
    assert replay.outcome == "running" or replay.length < 5
    assert len(seen) == replay.length + 1 and replay.length <= 5
    assert [len(trail) for _, trail in seen] == list(range(1, len(seen) + 1))
    for target, _ in seen[1:]:
        np.testing.assert_array_equal(target, seen[0][0])  # one episode: one target
    other = make_vec_env(spec, 3, seed=7)
    other.reset()
    assert not np.array_equal(other.sim.target[1], seen[0][0])  # env 1 of the batch, slot 1


def test_episode_run_finds_the_layout_batch(spec: Spec) -> None:
    scenario = PlannedScenario("shifted", "final", spec, 12, 3, "shifted")
    run = episode_run(scenario, seed=11, num_envs=100, episode=9)
    layout, env_seed = layout_seeds(11, "shifted", 3)[2]
    assert (run.seed, run.num_envs, run.episode) == (env_seed, 4, 1)
    assert run.spec.scenario.obstacles.layout_seed == layout
    plain = episode_run(PlannedScenario("p", "final", spec, 12, None, "p"), seed=11,
                        num_envs=6, episode=9)  # fmt: skip
    assert (plain.spec, plain.seed, plain.num_envs, plain.episode) == (spec, 11, 6, 9)
    with pytest.raises(ValueError, match=r"episode must be in \[0, 12\)"):
        episode_run(scenario, seed=11, num_envs=4, episode=12)
    assert LAYOUT_SEED_PATH == "scenario.obstacles.layout_seed"
