# A reward weight of .nan would poison every return.
# expect: rewards.terms.0.weight:7
# expect-message: expected a finite number, got nan
extends: bases/tiny.yaml
rewards:
  terms:
    - {kind: time_penalty, weight: .nan}
