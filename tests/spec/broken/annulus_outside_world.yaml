# A target annulus wholly outside the world (the world is 20 m wide).
# expect: scenario.target.spawn.radius:8
# expect-message: is not inside the world
extends: bases/tiny.yaml
overrides:
  scenario.target.spawn:
    kind: annulus
    radius: [30, 40]
    height: [1, 3]
