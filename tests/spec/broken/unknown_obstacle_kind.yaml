# A misspelled obstacle kind.
# expect: scenario.obstacles.fixed.1.kind:9
# expect-message: unknown obstacle kind 'cilinder'; did you mean 'cylinder'?
extends: bases/tiny.yaml
scenario:
  obstacles:
    fixed:
      - {kind: sphere, center: [0, 3, 3], radius: 1}
      - {kind: cilinder, position: [3, 3], radius: 1, height: 5}
