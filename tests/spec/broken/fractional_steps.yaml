# A whole number is needed.
# expect: termination.max_steps:6
# expect-message: expected a whole number, got 2.5
extends: bases/tiny.yaml
termination:
  max_steps: 2.5
