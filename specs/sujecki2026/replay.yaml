# The paper's own hyperparameters, trial by trial (no search): what the published settings and
# budgets give in this simulator.
#   uavspec run specs/sujecki2026/replay.yaml --jobs 2
# Stage by stage, slot k trains with Test k+1 of the paper's tables (per_trial values: Tables
# 2 and 4, 7 and 9, 12 and 14), with the paper's budgets (50,000 / 65,000 / 65,000 PPO steps;
# 250 / 260 / 260 REINFORCE episodes), the same selection rule and carry-over. Scenario,
# sensors, rewards, networks and the unseen-scenario evaluation are those of study.yaml.
extends: study.yaml
name: sujecki2026-replay
description: >
  The paper's published hyperparameters of every test (Tables 2, 4, 7, 9, 12, 14) and its
  budgets, replayed in the study's scenario, stages and unseen-scenario evaluation.

curriculum:
  stages:
    - name: open_field
      overrides:
        actions.locked: [throttle, roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 5], high: [24, 0, 5]}
        termination.max_steps: 200
      trials: 4
      budgets:
        ppo: {total_timesteps: 50000}         # Table 4
        reinforce: {num_episodes: 250}        # Table 2
      search:
        ppo:                                  # Table 4, Tests 1-4
          num_steps: {kind: fixed, value: 150}
          num_minibatches: {kind: fixed, value: 5}
          learning_rate: {kind: per_trial, values: [0.000058, 0.00021, 0.00024, 0.00079]}
          gamma: {kind: per_trial, values: [0.891, 0.985, 0.934, 0.956]}
          gae_lambda: {kind: per_trial, values: [0.857, 0.805, 0.800, 0.829]}
          clip_coef: {kind: per_trial, values: [0.278, 0.227, 0.233, 0.217]}
          ent_coef: {kind: per_trial, values: [0.051, 0.011, 0.011, 0.067]}
          vf_coef: {kind: per_trial, values: [0.902, 0.498, 0.568, 0.996]}
          max_grad_norm: {kind: per_trial, values: [0.758, 0.227, 0.143, 0.466]}
        reinforce:                            # Table 2, Tests 1-4
          max_steps: {kind: fixed, value: 200}
          learning_rate: {kind: per_trial, values: [0.00096, 0.00087, 0.00060, 0.00091]}
          gamma: {kind: per_trial, values: [0.975, 0.923, 0.950, 0.857]}
          std: {kind: per_trial, values: [0.136, 0.290, 0.918, 0.510]}
      eval_every: 10000
      eval_episodes: 20
      select: {metric: eval/success_rate, mode: max, last_k: 2}
      carry: best
    - name: vertical
      overrides:
        actions.locked: [roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 2], high: [24, 0, 10]}
      trials: 4
      budgets:
        ppo: {total_timesteps: 65000}         # Table 9
        reinforce: {num_episodes: 260}        # Table 7
      search:
        ppo:                                  # Table 9, Tests 1-4
          num_steps: {kind: fixed, value: 200}
          num_minibatches: {kind: fixed, value: 5}
          learning_rate: {kind: per_trial, values: [0.000124, 0.00003534, 0.000438, 0.000714]}
          gamma: {kind: per_trial, values: [0.986, 0.984, 0.893, 0.942]}
          gae_lambda: {kind: per_trial, values: [0.872, 0.829, 0.977, 0.913]}
          clip_coef: {kind: per_trial, values: [0.224, 0.217, 0.206, 0.161]}
          ent_coef: {kind: per_trial, values: [0.042, 0.018, 0.075, 0.040]}
          vf_coef: {kind: per_trial, values: [0.732, 0.444, 0.735, 0.526]}
          max_grad_norm: {kind: per_trial, values: [0.712, 0.652, 0.580, 0.546]}
        reinforce:                            # Table 7, Tests 1-4
          max_steps: {kind: fixed, value: 250}
          learning_rate: {kind: per_trial, values: [0.00017, 0.00059, 0.00031, 0.00044]}
          gamma: {kind: per_trial, values: [0.827, 0.945, 0.968, 0.860]}
          std: {kind: per_trial, values: [0.480, 0.371, 0.478, 0.286]}
      eval_every: 13000
      eval_episodes: 20
      select: {metric: eval/success_rate, mode: max, last_k: 2}
      carry: best
    - name: trees
      overrides:
        scenario.obstacles.count: [4, 12]
        scenario.obstacles.region_x: [4, 30]
        scenario.obstacles.region_y: [-14, 14]
        scenario.target.spawn: {kind: uniform_box, low: [14, -12, 2], high: [30, 12, 10]}
        scenario.agents.uav.spawn: {kind: uniform_box, low: [-2, -4, 3], high: [2, 4, 7]}
        scenario.agents.uav.face_target: true
        scenario.agents.uav.yaw_deg: [-20, 20]
      trials: 2
      budgets:
        ppo: {total_timesteps: 65000}         # Table 14
        reinforce: {num_episodes: 260}        # Table 12
      search:
        ppo:                                  # Table 14, Tests 1-2
          num_steps: {kind: fixed, value: 200}
          num_minibatches: {kind: fixed, value: 5}
          learning_rate: {kind: per_trial, values: [0.000576, 0.000417]}
          gamma: {kind: per_trial, values: [0.948, 0.857]}
          gae_lambda: {kind: per_trial, values: [0.843, 0.862]}
          clip_coef: {kind: per_trial, values: [0.127, 0.211]}
          ent_coef: {kind: per_trial, values: [0.0125, 0.0130]}
          vf_coef: {kind: per_trial, values: [0.499, 0.971]}
          max_grad_norm: {kind: per_trial, values: [0.641, 0.421]}
        reinforce:                            # Table 12, Tests 1-2
          max_steps: {kind: fixed, value: 250}
          learning_rate: {kind: per_trial, values: [0.000737, 0.000918]}
          gamma: {kind: per_trial, values: [0.876, 0.889]}
          std: {kind: per_trial, values: [0.110, 0.101]}
      eval_every: 13000
      eval_episodes: 30
      select: {metric: eval/success_rate, mode: max, last_k: 2}
