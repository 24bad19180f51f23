# A scalar where a mapping belongs.
# expect: termination:5
# expect-message: expected a mapping, got 100
extends: bases/tiny.yaml
termination: 100
