# A tiny two-stage study of the quickstart scenario for the study runner's tests (~1 s a trial).
extends: ../../../specs/quickstart.yaml
name: tiny-study
seed: 3
algorithms:
  - {kind: ppo, num_envs: 8, num_steps: 32, num_minibatches: 2, update_epochs: 1,
     actor: {hidden: [16, 16]}, critic: {hidden: [16, 16]}}
  - {kind: reinforce, num_envs: 8, max_steps: 64, actor: {hidden: [16, 16]},
     critic: {hidden: [16, 16]}}
curriculum:
  stages:
    - name: near
      overrides:
        scenario.target.spawn.radius: [3, 5]
        actions.locked: [yaw_rate]
      trials: 2
      budget: {total_timesteps: 1024}
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 1.0e-4, high: 1.0e-3}
          gae_lambda: {kind: categorical, choices: [0.9, 0.95]}
        reinforce:
          learning_rate: {kind: uniform, low: 1.0e-3, high: 2.0e-3}
      eval_every: 512
      eval_episodes: 4
      select: {metric: eval/episodic_return, last_k: 2}
    - name: full
      trials: 2
      budget: {total_timesteps: 1024}
      search:
        ppo:
          clip_coef: {kind: uniform, low: 0.1, high: 0.3}
      eval_every: 512
      eval_episodes: 4
      select: {metric: eval/episodic_return}
termination: {max_steps: 60}
evaluation:
  episodes: 8
  trajectories: 2
