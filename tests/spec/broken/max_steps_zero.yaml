# An episode needs at least one step.
# expect: termination.max_steps:6
# expect-message: must be >= 1, got 0
extends: bases/tiny.yaml
termination:
  max_steps: 0
