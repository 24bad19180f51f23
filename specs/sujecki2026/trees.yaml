# Stage 3: trees in varied layouts (a new layout every episode) and full multi-axis control.
extends: base.yaml
name: sujecki2026-trees
overrides:
  scenario.obstacles.count: [4, 12]
  scenario.obstacles.region_x: [4, 30]
  scenario.obstacles.region_y: [-14, 14]
  scenario.target.spawn: {kind: uniform_box, low: [14, -12, 2], high: [30, 12, 10]}
  scenario.agents.uav.spawn: {kind: uniform_box, low: [-2, -4, 3], high: [2, 4, 7]}
  scenario.agents.uav.face_target: true
  scenario.agents.uav.yaw_deg: [-20, 20]
