# An error inside a base file is reported in the base file, at its line.
# expect: scenario.agents.0.dynamics.mass:9
# expect-file: bases/bad_mass.yaml
# expect-message: must be > 0, got -2.0
extends: bases/bad_mass.yaml
name: child
