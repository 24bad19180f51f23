# The airstrike of Källström & Heintz 2020 (specs/kallstrom2020/airstrike.yaml) at a reduced
# budget for `make test`: tuple actions (a goal x a speed) with Gumbel-softmax goal heads,
# a preference theta shared per game, MADDPG beside independent DDPG (centralised: false),
# tested at theta 0.2, 0.5 and 0.8 with each objective's sum per game; 2,000 game steps per
# algorithm, the strike aircraft starting 18-24 km from the target (so some games reach it),
# games of at most 60 decisions, 4 test games per theta (seconds).
extends: ../../../specs/kallstrom2020/airstrike.yaml
name: kallstrom2020-airstrike-reduced
overrides:
  termination.max_steps: 60
  scenario.agents.0.spawn: {kind: uniform_box, low: [-24000, -4000, 5000], high: [-18000, 4000, 5000]}
  scenario.agents.1.spawn: {kind: uniform_box, low: [-30000, -10000, 5000], high: [-15000, 10000, 5000]}
  algorithms.maddpg.total_timesteps: 2000
  algorithms.maddpg.num_envs: 8
  algorithms.maddpg.learning_starts: 512
  algorithms.maddpg.batch_size: 64
  algorithms.maddpg.train_every: 50
  algorithms.ddpg.total_timesteps: 2000
  algorithms.ddpg.num_envs: 8
  algorithms.ddpg.learning_starts: 512
  algorithms.ddpg.batch_size: 64
  algorithms.ddpg.train_every: 50
  evaluation.episodes: 4
  evaluation.num_envs: 4
curriculum:
  stages:
    - name: main
      trials: 1
      sampler: {kind: random}
      pruner: {kind: none}
      eval_every: 1000
      eval_episodes: 2
      select: {metric: eval/strike/episodic_return, mode: max}
