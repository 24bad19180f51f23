# A misspelt PPO hyperparameter in a study with two searched stages: one problem, at the key.
# expect: algorithms.0.lr:7
# expect-message: 'lr' is not a hyperparameter of ppo; did you mean 'learning_rate'?
extends: bases/tiny.yaml
algorithms:
  - kind: ppo
    lr: 0.001
curriculum:
  stages:
    - name: near
      trials: 2
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 1.0e-4, high: 1.0e-3}
    - name: far
      trials: 2
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 1.0e-4, high: 1.0e-3}
evaluation:
  episodes: 10
