# A fixed target beyond the world's x extent.
# expect: scenario.target.spawn.position:7
# expect-message: is outside the world
extends: bases/tiny.yaml
scenario:
  target:
    spawn: {kind: fixed, position: [50, 0, 2]}
