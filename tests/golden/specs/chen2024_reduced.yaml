# The attacker/defender study (specs/chen2024/redesigned.yaml) at a reduced budget for `make
# test`: the same game, 17 observations, reward terms, outcomes, SAC v1 for both drones and the
# two test starts, with 24 training games of at most 40 decisions, small batches and 20 test
# games per start (seconds on one core).
extends: ../../../specs/chen2024/redesigned.yaml
name: chen2024-reduced
overrides:
  termination.max_steps: 40
  algorithms.sac_vs_sac.total_games: 24
  algorithms.sac_vs_sac.roles.defender.algorithm.batch_size: 64
  algorithms.sac_vs_sac.roles.defender.algorithm.learning_starts: 256
  algorithms.sac_vs_sac.roles.attacker.algorithm.batch_size: 64
  algorithms.sac_vs_sac.roles.attacker.algorithm.learning_starts: 256
evaluation:
  episodes: 20
  num_envs: 10
  deterministic: false
  trajectories: 0
  scenarios:
    - {name: paper_start, set: final}
    - {name: changed_start, spec: ../../../specs/chen2024/changed_start.yaml, overrides: {termination.max_steps: 40}, set: final}
