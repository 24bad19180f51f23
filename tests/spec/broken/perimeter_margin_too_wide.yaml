# A perimeter margin wider than half the world: no boundary is left to spawn on.
# expect: scenario.target.spawn.margin:8
# expect-message: margin must be <= 10 m
extends: bases/tiny.yaml
overrides:
  scenario.target.spawn:
    kind: perimeter
    margin: 11
    height: [1, 3]
