# The unseen test scenario: a tree layout and target region never used in training, and varied
# start positions (Table 17: 100 attempts).
extends: base.yaml
name: sujecki2026-test-unseen
overrides:
  scenario.obstacles.count: 9
  scenario.obstacles.layout_seed: 170
  scenario.obstacles.region_x: [-28, -4]
  scenario.obstacles.region_y: [-14, 14]
  scenario.target.spawn: {kind: uniform_box, low: [-30, -12, 3], high: [-20, 12, 9]}
  scenario.agents.uav.spawn: {kind: uniform_box, low: [2, -4, 3], high: [6, 4, 7]}
  scenario.agents.uav.face_target: true
  scenario.agents.uav.yaw_deg: [-20, 20]
