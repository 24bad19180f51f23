"""Specs of several agents for the game tests (not in specs/): three agents, two of one group."""

from __future__ import annotations

from pathlib import Path

from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

SPECS = Path(__file__).resolve().parents[2] / "specs"

THREE = """\
name: one_vs_two
seed: 3
scenario:
  world: {shape: box, x: [-20, 20], y: [-20, 20], ceiling: 12}
  target: {spawn: {kind: fixed, position: [0, 0, 11]}, radius: 0.5}
  physics: {dt: 0.05, action_repeat: 2}
  agents:
    - name: hunter
      team: red
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 6.0}
      spawn: {kind: uniform_box, low: [-5, -5, 3], high: [5, 5, 5]}
      sensors:
        - {kind: relative, name: to_blue_1, other: blue_1, quantities: [position, velocity]}
        - {kind: relative, name: to_blue_2, other: blue_2, quantities: [position, velocity]}
      rewards: {terms: [{kind: closing_speed, other: blue_1}, {kind: time_penalty, weight: 0.01}]}
    - name: blue_1
      team: blue
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 5.0}
      spawn: {kind: uniform_box, low: [8, 8, 1], high: [12, 12, 2]}
    - name: blue_2
      team: blue
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 5.0}
      spawn: {kind: uniform_box, low: [-12, 8, 3], high: [-8, 12, 6]}
      yaw_deg: [-90, 90]
sensors:
  - {kind: relative, other: hunter, quantities: [position, velocity], frame: body}
  - {kind: position}
  - {kind: imu}
rewards:
  terms:
    - {kind: closing_speed, other: hunter, weight: -1.0}
    - {kind: ground_collision, weight: 5.0}
termination: {max_steps: 60}
outcomes:
  - {kind: proximity, name: caught_1, between: [hunter, blue_1], within: 1.0, winner: red}
  - {kind: proximity, name: caught_2, between: [hunter, blue_2], within: [1.0, 1.0, 0.5], winner: red}
  - {kind: time_limit, winner: blue}
"""


def three_agents(tmp_path: Path, overrides: dict | None = None) -> Spec:
    path = tmp_path / "one_vs_two.yaml"
    path.write_text(THREE)
    return load_spec(path, overrides, several_agents=True)


def pursuit(overrides: dict | None = None) -> Spec:
    return load_spec(SPECS / "pursuit_1v1.yaml", overrides, several_agents=True)
