# The paper's own hyperparameters, no search: what the published settings give in this simulator.
#   uavspec run specs/sujecki2026/replay.yaml
# The stage schema has one search space per algorithm and stage, shared by all its trials, so a
# `fixed` entry sets a value for every trial of the stage: per-trial fixed values (Tests 1-4 of
# Tables 2, 4, 7, 9, 12, 14 side by side) cannot be written yet. This spec therefore replays the
# chain the paper selected (Tables 6, 11, 16): PPO Test 2 -> Test 2 -> Test 1 and REINFORCE
# Test 2 -> Test 2 -> Test 2, one trial per stage, each carried into the next stage.
# Scenario, algorithms, evaluation and report are those of study.yaml.
extends: study.yaml
name: sujecki2026-replay
description: >
  The paper's selected hyperparameters per stage (no search), same scenario, stages, budgets,
  unseen-scenario evaluation and seeds as study.yaml.

curriculum:
  stages:
    - name: open_field
      overrides:
        actions.locked: [throttle, roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 5], high: [24, 0, 5]}
        termination.max_steps: 200
      trials: 1
      budgets:
        ppo: {total_timesteps: 50000}         # Table 4
        reinforce: {num_episodes: 250}        # Table 2
      search:
        ppo:                                  # Table 4, Test 2
          num_steps: {kind: fixed, value: 150}
          learning_rate: {kind: fixed, value: 0.00021}
          gamma: {kind: fixed, value: 0.985}
          num_minibatches: {kind: fixed, value: 5}
          gae_lambda: {kind: fixed, value: 0.805}
          clip_coef: {kind: fixed, value: 0.227}
          ent_coef: {kind: fixed, value: 0.011}
          vf_coef: {kind: fixed, value: 0.498}
          max_grad_norm: {kind: fixed, value: 0.227}
        reinforce:                            # Table 2, Test 2
          max_steps: {kind: fixed, value: 200}
          learning_rate: {kind: fixed, value: 0.00087}
          gamma: {kind: fixed, value: 0.923}
          std: {kind: fixed, value: 0.290}
      eval_every: 10000
      eval_episodes: 20
      select: {metric: eval/success_rate, mode: max, last_k: 2}
      carry: best
    - name: vertical
      overrides:
        actions.locked: [roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 2], high: [24, 0, 10]}
      trials: 1
      budgets:
        ppo: {total_timesteps: 65000}         # Table 9
        reinforce: {num_episodes: 260}        # Table 7
      search:
        ppo:                                  # Table 9, Test 2
          num_steps: {kind: fixed, value: 200}
          learning_rate: {kind: fixed, value: 0.00003534}
          gamma: {kind: fixed, value: 0.984}
          num_minibatches: {kind: fixed, value: 5}
          gae_lambda: {kind: fixed, value: 0.829}
          clip_coef: {kind: fixed, value: 0.217}
          ent_coef: {kind: fixed, value: 0.018}
          vf_coef: {kind: fixed, value: 0.444}
          max_grad_norm: {kind: fixed, value: 0.652}
        reinforce:                            # Table 7, Test 2
          max_steps: {kind: fixed, value: 250}
          learning_rate: {kind: fixed, value: 0.00059}
          gamma: {kind: fixed, value: 0.945}
          std: {kind: fixed, value: 0.371}
      eval_every: 13000
      eval_episodes: 20
      select: {metric: eval/success_rate, mode: max, last_k: 2}
      carry: best
    - name: trees
      overrides:
        scenario.obstacles.count: [4, 10]
        scenario.obstacles.region_x: [4, 30]
        scenario.obstacles.region_y: [-12, 12]
        scenario.target.spawn: {kind: uniform_box, low: [14, -10, 2], high: [28, 10, 10]}
        scenario.agents.uav.spawn: {kind: uniform_box, low: [-2, -3, 3], high: [2, 3, 7]}
        scenario.agents.uav.face_target: true
        scenario.agents.uav.yaw_deg: [-20, 20]
      trials: 1
      budgets:
        ppo: {total_timesteps: 65000}         # Table 14
        reinforce: {num_episodes: 260}        # Table 12
      search:
        ppo:                                  # Table 14, Test 1
          num_steps: {kind: fixed, value: 200}
          learning_rate: {kind: fixed, value: 0.000576}
          gamma: {kind: fixed, value: 0.948}
          num_minibatches: {kind: fixed, value: 5}
          gae_lambda: {kind: fixed, value: 0.843}
          clip_coef: {kind: fixed, value: 0.127}
          ent_coef: {kind: fixed, value: 0.0125}
          vf_coef: {kind: fixed, value: 0.499}
          max_grad_norm: {kind: fixed, value: 0.641}
        reinforce:                            # Table 12, Test 2
          max_steps: {kind: fixed, value: 250}
          learning_rate: {kind: fixed, value: 0.000918}
          gamma: {kind: fixed, value: 0.889}
          std: {kind: fixed, value: 0.101}
      eval_every: 13000
      eval_episodes: 20
      select: {metric: eval/success_rate, mode: max, last_k: 2}
