# Chen et al. (2024), Fig. 16: the redesigned drones tested from a changed start, not
# retrained. The paper prints the new attacker start and flag as (20, 20, 15) and (10, 10, 10),
# the old values: a sign was lost in print. Our choice: the x coordinates mirrored, attacker at
# (-20, 20, 15) and the flag at (-10, 10, 10); the defender stays at (0, 0, 15). Every distance
# of the start is the old one, the geometry is the mirror image the drones never saw.
#   uavspec evaluate reports/chen2024/checkpoints/redesigned-seed0.pt specs/chen2024/changed_start.yaml --stochastic --episodes 500
extends: redesigned.yaml
name: chen2024_changed_start
description: >
  Chen et al. (2024) attacker/defender capture the flag, redesigned rewards, the attacker and
  the flag moved (x mirrored): a test scenario for the redesigned drones.
overrides:
  scenario.agents.attacker.spawn: {kind: fixed, position: [-20, 20, 15]}
  scenario.target.spawn: {kind: fixed, position: [-10, 10, 10]}
evaluation:
  episodes: 500
  num_envs: 100
  deterministic: false
  trajectories: 5
  scenarios: []   # not redesigned.yaml's (which name this file)
