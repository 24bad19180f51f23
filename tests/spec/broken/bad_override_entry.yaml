# An override selecting a reward term that is not there.
# expect: rewards.terms.time_penalt.weight:6
# expect-message: no entry 'time_penalt' in 'rewards.terms'; did you mean 'time_penalty'?
extends: bases/tiny.yaml
overrides:
  rewards.terms.time_penalt.weight: 2
