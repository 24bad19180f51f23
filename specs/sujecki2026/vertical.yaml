# Stage 2: adds the vertical axis (throttle); the target ahead at a varying height.
extends: base.yaml
name: sujecki2026-vertical
overrides:
  actions.locked: [roll, yaw_rate]
  scenario.target.spawn: {kind: uniform_box, low: [12, 0, 2], high: [24, 0, 10]}
