# An override whose value is invalid points at the override.
# expect: scenario.agents.0.dynamics.mass:6
# expect-message: must be > 0, got -3
extends: bases/tiny.yaml
overrides:
  scenario.agents.uav.dynamics.mass: -3
