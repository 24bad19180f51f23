# Two reward terms with one name.
# expect: rewards:5 | rewards.terms.1.kind:8
# expect-message: time_penalty
extends: bases/tiny.yaml
rewards:
  terms:
    - {kind: time_penalty, weight: 0.1}
    - {kind: time_penalty, weight: 0.2}
