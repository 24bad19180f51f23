# Stage 1: open field, forward/backward motion only (pitch); the target straight ahead.
extends: base.yaml
name: sujecki2026-open-field
overrides:
  actions.locked: [throttle, roll, yaw_rate]
  scenario.target.spawn: {kind: uniform_box, low: [12, 0, 5], high: [24, 0, 5]}
  termination.max_steps: 200
