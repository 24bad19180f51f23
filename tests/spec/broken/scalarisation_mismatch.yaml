# A scalarised objective no term belongs to.
# expect: rewards:5 | rewards.scalarisation.weights.sped:9
# expect-message: sped
extends: bases/tiny.yaml
rewards:
  terms:
    - {kind: time_penalty, objective: speed}
  scalarisation:
    weights: {sped: 1.0}
