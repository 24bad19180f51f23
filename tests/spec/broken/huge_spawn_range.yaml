# A spawn box of 1e308 m would overflow at reset; physical quantities are bounded.
# expect: scenario.agents.0.spawn.high.0:9
# expect-message: must be <= 1000000
extends: bases/tiny.yaml
overrides:
  scenario.agents.0.spawn:
    kind: uniform_box
    low: [-1, -1, 1]
    high: [1.0e+308, 1, 3]
