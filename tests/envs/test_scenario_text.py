"""The scenario in words: known sentences for a known spec, and changes as path: old -> new."""

from __future__ import annotations

import pytest

from uavspec.envs.scenario_text import describe_changes, describe_world
from uavspec.envs.stages import apply_to_spec
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

SPEC = """\
name: words
scenario:
  world: {shape: cylinder, radius: 30, ceiling: 20}
  obstacles:
    count: [4, 12]
    region_x: [5, 25]
    layout_seed: 17
    fixed:
      - {kind: box, center: [10, 0, 5], size: [1, 8, 10]}
      - {kind: sphere, center: [0, 5, 6], radius: {dist: uniform, low: 1, high: 2}}
  target: {spawn: {kind: annulus, radius: [8, 14], height: [2, 6]}, radius: 1.5}
  wind: {speed: 3, direction_deg: 90, gust_std: 0.5}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 3.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
      yaw_deg: [-30, 30]
      face_target: true
sensors:
  - {kind: target_relative, noise_std: 0.1}
  - {kind: time_fraction}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
termination: {max_steps: 20}
"""


@pytest.fixture(scope="module")
def spec(tmp_path_factory: pytest.TempPathFactory) -> Spec:
    path = tmp_path_factory.mktemp("words") / "words.yaml"
    path.write_text(SPEC)
    return load_spec(path)


def test_world_in_words(spec: Spec) -> None:
    assert describe_world(spec) == [
        "world: cylinder of radius 30 m about (0, 0), ground at 0 m, ceiling 20 m above it",
        "fixed obstacles: 2",
        "  box at (10, 0, 5) size (1, 8, 10) m",
        "  sphere at (0, 5, 6) r uniform[1, 2] m",
        "random trees: 4-12, radius 0.3-0.6 m, height 6-12 m, in x 5-25 m, y -50 to 50 m; at "
        "least 2 m apart, none within 3 m of the start or target; one fixed layout "
        "(layout_seed 17)",
        "start of 'uav': fixed at (0, 0, 2) m, heading -30 to 30 deg from the target's bearing",
        "target: uniform in a ring about (0, 0), radius 8-14 m, height 2-6 m; reached within 1.5 m",
        "wind: 3 m/s towards 90 deg, gusts std 0.5 m/s (tau 2 s)",
        "sensor noise: target_relative noise std 0.1",
    ]


def test_changes_in_words(spec: Spec) -> None:
    changed = apply_to_spec(
        spec,
        {
            "scenario.obstacles.count": [14, 18],
            "scenario.target.spawn": {"kind": "fixed", "position": [9, 0, 3]},
            "scenario.agents.uav.face_target": False,
            "sensors.time_fraction.noise_std": 0.2,
        },
        "test",
    )
    assert describe_changes(spec, changed) == [
        "obstacles.count: 4-12 -> 14-18",
        "target.spawn: annulus (center [0, 0], radius 8-14, height 2-6) -> fixed (position "
        "[9, 0, 3])",
        "agents.uav.face_target: true -> false",
        "sensors.time_fraction.noise_std: 0 -> 0.2",
    ]
    assert describe_changes(spec, spec) == []


def test_a_renamed_spec_says_so(spec: Spec) -> None:
    renamed = apply_to_spec(spec, {"name": "other"}, "test")
    assert describe_changes(spec, renamed) == ["name: words -> other"]
