# A child spec: extends tiny, changes a few values, overrides two more by dotted path.
extends: tiny.yaml
name: child
scenario:
  world: {ceiling: 20}
  obstacles: {count: [1, 3]}
sensors:
  - kind: time_fraction
    name: clock
  - kind: time_fraction
    name: clock2
    stack: 2
actions: {locked: [vz]}
overrides:
  rewards.terms.time_penalty.weight: 0.5
  termination.max_steps: 250
  scenario.agents.uav.dynamics.mass: 2.0
