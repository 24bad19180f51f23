# An override addresses a fixed obstacle by a name it does not have.
# expect: scenario.obstacles.fixed.wall_lft.size.0:11
# expect-message: no entry 'wall_lft' in 'scenario.obstacles.fixed'; did you mean 'wall_left'?
extends: bases/tiny.yaml
scenario:
  obstacles:
    fixed:
      - {kind: box, name: wall_left, center: [0, 5, 2], size: [1, 1, 1]}
      - {kind: box, name: wall_right, center: [0, -5, 2], size: [1, 1, 1]}
overrides:
  scenario.obstacles.fixed.wall_lft.size.0: 3
