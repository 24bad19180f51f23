# Named fixed obstacles, a box turned about the vertical, overrides that address them by name.
extends: tiny.yaml
name: named_obstacles
scenario:
  obstacles:
    fixed:
      - {kind: box, name: wall_left, center: [2, 6, 3], size: [8, 0.5, 6], yaw_deg: 30}
      - {kind: box, name: wall_right, center: [2, -6, 3], size: [8, 0.5, 6]}
      - {kind: cylinder, name: mast, position: [-6, 0], radius: 0.3, height: 8}
      - {kind: sphere, center: [-4, 4, 5], radius: 1}
overrides:
  scenario.obstacles.fixed.wall_left.center.0: 3
  scenario.obstacles.fixed.wall_right.yaw_deg: -15
  scenario.obstacles.fixed.mast.position.1: 2
