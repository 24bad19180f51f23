# The reconnaissance task of Källström & Heintz 2020 (specs/kallstrom2020/recon_cur1.yaml) at a
# reduced budget for `make test`: two fixed-wing aircraft, points of interest, curriculum Cur1
# over the area radius (parameter_schedule), MADDPG, tested at 5, 10
# and 20 km; 3,000 game steps, 10 test episodes per radius (seconds).
extends: ../../../specs/kallstrom2020/recon_cur1.yaml
name: kallstrom2020-recon-reduced
overrides:
  termination.max_steps: 60
  algorithms.maddpg.total_timesteps: 3000
  algorithms.maddpg.num_envs: 8
  algorithms.maddpg.learning_starts: 512
  algorithms.maddpg.batch_size: 64
  algorithms.maddpg.train_every: 50
  evaluation.episodes: 10
  evaluation.num_envs: 10
curriculum:
  stages:
    - name: main
      trials: 1
      sampler: {kind: random}
      pruner: {kind: none}
      eval_episodes: 4
      select: {metric: eval/aircraft/episodic_return, mode: max}
      parameter_schedule:
        - {path: scenario.parameters.R, low: 5000.0, high: 5000.0, until_step: 600}
        - {path: scenario.parameters.R, low: 5000.0, high: 10000.0, until_step: 1200}
        - {path: scenario.parameters.R, low: 10000.0, high: 15000.0, until_step: 1800}
        - {path: scenario.parameters.R, low: 10000.0, high: 20000.0}
