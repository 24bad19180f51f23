# An override path with a typo.
# expect: scenario.obstacels.count:6
# expect-message: no key 'obstacels' in 'scenario'; did you mean 'obstacles'?
extends: bases/tiny.yaml
overrides:
  scenario.obstacels.count: 8
