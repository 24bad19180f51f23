# A misspelled algorithm kind.
# expect: algorithms.0.kind:6
# expect-message: unknown algorithm kind 'ppoo'; did you mean 'ppo'?
extends: bases/tiny.yaml
algorithms:
  - {kind: ppoo}
