# The observation ablation (the paper's future work): one protocol, four sensor sets.
#   python runners/sujecki2026_ablation.py        (runs the four variants, writes the table)
# Each variant trains PPO through the same three stages with the fixed hyperparameters of
# study.yaml's ppo entry (one trial per stage: no search, so the sensors are the only
# difference), a 1.5M-step trees stage instead of 2.5M, and is tested 100 times in the unseen
# scenario seen through its own sensors. full.yaml is the control with the study's sensors.
extends: ../study.yaml
name: sujecki2026-ablation
description: >
  Observation ablation: PPO with fixed hyperparameters through the three stages, one sensor
  set per variant, tested in the unseen scenario.
algorithms:
  - kind: ppo
    actor: {hidden: [64, 32, 16], activation: relu}
    critic: {hidden: [64, 32, 16], activation: relu}
    num_envs: 16
    num_steps: 150
    num_minibatches: 5
    update_epochs: 4
    total_timesteps: 50000
    log_std_init: -1.0
overrides:
  curriculum.stages.open_field.trials: 1
  curriculum.stages.open_field.search: {}
  curriculum.stages.open_field.budgets: {ppo: {total_timesteps: 50000}}
  curriculum.stages.vertical.trials: 1
  curriculum.stages.vertical.search: {}
  curriculum.stages.vertical.budgets: {ppo: {total_timesteps: 130000}}
  curriculum.stages.trees.trials: 1
  curriculum.stages.trees.search: {}
  curriculum.stages.trees.budgets: {ppo: {total_timesteps: 1500000}}
  curriculum.stages.trees.eval_every: 150000
  evaluation.repeat_seeds: []
