# The quadrotor study (specs/sujecki2026/study.yaml) at a reduced budget for `make test`: the
# same scenario, 147 observations, 15 reward terms, networks, three stages with carry-over,
# search spaces, selection and unseen-scenario test, with 2/2/1 trials, a few thousand steps
# per trial, 20 test episodes and 2 repeat seeds (about a minute on 2 cores).
extends: ../../../specs/sujecki2026/study.yaml
name: sujecki2026-reduced
overrides:
  curriculum.stages.open_field.trials: 2
  curriculum.stages.open_field.budgets: {ppo: {total_timesteps: 4800}, reinforce: {num_episodes: 20}}
  curriculum.stages.open_field.eval_every: 2400
  curriculum.stages.open_field.eval_episodes: 5
  curriculum.stages.vertical.trials: 2
  curriculum.stages.vertical.budgets: {ppo: {total_timesteps: 6400}, reinforce: {num_episodes: 20}}
  curriculum.stages.vertical.eval_every: 3200
  curriculum.stages.vertical.eval_episodes: 5
  curriculum.stages.trees.trials: 1
  curriculum.stages.trees.budgets: {ppo: {total_timesteps: 6400}, reinforce: {num_episodes: 20}}
  curriculum.stages.trees.eval_every: 3200
  curriculum.stages.trees.eval_episodes: 5
  evaluation.episodes: 20
  # the study's old single test (its golden numbers); the scenario set of study.yaml is
  # tested by tests/study/test_evaluation_scenarios.py
  evaluation.spec: ../../../specs/sujecki2026/test_unseen.yaml
  evaluation.scenarios: []
  evaluation.repeat_seeds: [1, 2]
