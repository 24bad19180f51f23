# The airstrike of Källström & Heintz 2020 (specs/kallstrom2020/airstrike.yaml) at a reduced
# budget for `make test`: tuple actions (a goal x a speed) with Gumbel-softmax goal heads,
# a preference theta shared per game, MADDPG beside independent DDPG (centralised: false),
# tested at theta 0.2, 0.5 and 0.8 with each objective's sum per game; 3,000 game steps per
# algorithm, games of at most 120 decisions, 6 test games per theta (seconds).
extends: ../../../specs/kallstrom2020/airstrike.yaml
name: kallstrom2020-airstrike-reduced
overrides:
  termination.max_steps: 120
  algorithms.maddpg.total_timesteps: 3000
  algorithms.maddpg.num_envs: 8
  algorithms.maddpg.learning_starts: 512
  algorithms.maddpg.batch_size: 64
  algorithms.maddpg.train_every: 50
  algorithms.ddpg.total_timesteps: 3000
  algorithms.ddpg.num_envs: 8
  algorithms.ddpg.learning_starts: 512
  algorithms.ddpg.batch_size: 64
  algorithms.ddpg.train_every: 50
  evaluation.episodes: 6
  evaluation.num_envs: 6
curriculum:
  stages:
    - name: main
      trials: 1
      sampler: {kind: random}
      pruner: {kind: none}
      eval_episodes: 4
      select: {metric: eval/strike/episodic_return, mode: max}
