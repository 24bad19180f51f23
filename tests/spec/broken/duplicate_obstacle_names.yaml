# Two fixed obstacles with one name (an unnamed one beside them is fine).
# expect: scenario.obstacles.fixed.2.name:13
# expect-message: duplicate obstacle name 'wall' (also at line 11)
extends: bases/tiny.yaml
scenario:
  obstacles:
    fixed:
      - kind: box
        center: [0, 5, 2]
        size: [1, 1, 1]
        name: wall
      - {kind: box, center: [0, -5, 2], size: [1, 1, 1]}
      - {kind: cylinder, name: wall, position: [3, 3], radius: 0.5, height: 4}
