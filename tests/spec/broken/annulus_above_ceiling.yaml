# An agent annulus whose heights reach above the ceiling (10 m).
# expect: scenario.agents.0.spawn.height:9
# expect-message: above the ground leaves the world
extends: bases/tiny.yaml
overrides:
  scenario.agents.0.spawn:
    kind: annulus
    radius: [1, 2]
    height: [5, 12]
