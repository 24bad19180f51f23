# The paper's own settings, trial by trial (no search): what the published hyperparameters,
# budgets, update cadence, chosen tests and reward forms give in this simulator.
#   uavspec run specs/sujecki2026/replay.yaml --jobs 2
# Stage by stage, slot k trains with Test k+1 of the paper's tables (per_trial values: Tables
# 2 and 4, 7 and 9, 12 and 14), with the paper's budgets (50,000 / 65,000 / 65,000 PPO steps;
# 250 / 260 / 260 REINFORCE episodes) and carry-over. What else is the paper's here:
# - Cadence: one env, so PPO updates every num_steps = 150 (stage 1) / 200 (stages 2-3) env
#   steps (about 333 / 325 / 325 updates a stage; study.yaml: 16 envs, about 21 / 41 / 780), and
#   REINFORCE updates after every episode. update_epochs (4) is ours: the paper does not give it.
# - Chosen tests: select.slot carries the tests the paper selected (Tables 6, 11 and 16:
#   REINFORCE test 2, 2, 2; PPO test 2, 2, 1), not our metric rule (which still scores each
#   trial as its Optuna objective). No pruning: the paper ran every test to its end.
# - REINFORCE: the paper's L = E[log pi(a_t|s_t) R_t] (baseline none, no advantage
#   normalisation) with its "dynamic exploration" read as a learned state-independent std
#   that starts at each test's std (see the reinforce std_schedule field for why this reading).
# - Rewards (Table 1 / Sec. 2.5): approach and moving-away as indicators of each step that
#   reduces / increases the distance (study.yaml: progress, proportional to the closing speed),
#   the obstacle proximity penalty once per entry into the zone, a trigger event (study.yaml:
#   every step inside), and Table 1's "Stable Flight Behavior" term (study.yaml has none). The
#   weights are ours (the paper does not publish them); study.yaml keeps our forms as variants.
# - Stage 2 places one or two trees along the path (the paper's second configuration, "one or
#   more obstacles placed along the path to the target"): low trees (4-8 m) in a corridor
#   between the start and the target. Roll is locked in this stage here, so a policy must climb
#   over them rather than fly round.
# Not expressed: the paper's cascade has a position loop above the attitude loop (ours takes
# attitude commands, control: attitude), and its test target is a ground location (ours is a
# sphere in the air, 3-9 m up; the stages' targets are 2-10 m up). Sensors, networks and the
# unseen-scenario evaluation are those of study.yaml.
extends: study.yaml
name: sujecki2026-replay
description: >
  The paper's published hyperparameters of every test (Tables 2, 4, 7, 9, 12, 14), its budgets,
  update cadence (one env), selected tests and reward forms, replayed in the study's scenario,
  stages and unseen-scenario evaluation.

algorithms:
  - kind: ppo
    actor: {hidden: [64, 32, 16], activation: relu}
    critic: {hidden: [64, 32, 16], activation: relu}
    num_envs: 1                       # the paper: one agent, an update every num_steps steps
    num_steps: 150
    num_minibatches: 5
    update_epochs: 4
    total_timesteps: 50000
    log_std_init: -1.0
  - kind: reinforce
    actor: {hidden: [64, 32, 16], activation: relu}
    num_envs: 1                       # one episode per update
    max_steps: 200
    num_episodes: 250
    baseline: none                    # the paper's R_t
    norm_adv: false
    std_schedule: learned             # the paper's "dynamic exploration" (our reading)
    normalize_obs: true
    std: 0.3

rewards:
  terms:
    - {kind: throttle_reversal, weight: 0.05, threshold: 0.5}
    - {kind: height_alignment, weight: 0.02, tolerance: 1.0}
    - {kind: height_deviation, weight: 0.05, threshold: 3.0, scale: 5.0}
    - {kind: throttle_usage, weight: 0.005}
    - {kind: accumulated_rotation, weight: 0.05, limit_rad: 6.2832}
    - {kind: approach_target, mode: indicator, weight: 0.2}    # each step with d_t < d_{t-1}
    - {kind: moving_away, mode: indicator, weight: 0.2}        # each step with d_t > d_{t-1}
    - {kind: below_min_height, weight: 0.1, min_height: 1.0}
    - {kind: leave_radius, weight: 4.0, radius: 35.0}
    - {kind: timeout, weight: 5.0}
    - {kind: target_reached, weight: 50.0, time_bonus: 1.0}
    - {kind: obstacle_trigger, mode: on_entry, weight: 5.0}    # the trigger event, once per entry
    - {kind: ground_collision, weight: 20.0}
    - {kind: obstacle_collision, weight: 50.0}
    # Table 1's Stable Flight Behavior; small, so that hovering never pays more than the target
    - {kind: stable_flight, weight: 0.01}
    - {kind: out_of_bounds, weight: 50.0}              # ours (the world's ceiling), as study.yaml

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
      pruner: {kind: none}
      select: {metric: eval/success_rate, mode: max, last_k: 2, slot: {ppo: 1, reinforce: 1}}
      carry: best
    - name: vertical
      overrides:
        actions.locked: [roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 2], high: [24, 0, 10]}
        scenario.obstacles.count: [1, 2]            # "one or more obstacles along the path"
        scenario.obstacles.region_x: [5, 10]        # between the start (x 0) and the target
        scenario.obstacles.region_y: [-2, 2]        #   (x >= 12; keep_out 4 m from both)
        scenario.obstacles.height: [4, 8]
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
      pruner: {kind: none}
      select: {metric: eval/success_rate, mode: max, last_k: 2, slot: {ppo: 1, reinforce: 1}}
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
      pruner: {kind: none}
      select: {metric: eval/success_rate, mode: max, last_k: 2, slot: {ppo: 0, reinforce: 1}}
