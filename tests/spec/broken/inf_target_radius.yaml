# An infinite success radius.
# expect: scenario.target.radius:6
# expect-message: expected a finite number
extends: bases/tiny.yaml
scenario:
  target: {radius: .inf}
