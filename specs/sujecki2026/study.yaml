# Sujecki & Frąszczak (Sensors 2026): the whole study in one command.
#   uavspec run specs/sujecki2026/study.yaml            (--quick: a smoke run, budgets / 10)
# REINFORCE vs PPO through three curriculum stages (open field -> vertical axis -> trees), 4, 4
# and 2 Optuna candidates per stage, the selected (best) policy of a stage initialising every
# candidate of the next, then a development set and a final held-out suite of evaluation
# scenarios, repeated over 3 training seeds. The stage overrides are copies of open_field.yaml,
# vertical.yaml and trees.yaml (which stay standalone scenario specs).
extends: base.yaml
name: sujecki2026
description: >
  REINFORCE (actor 147-64-32-16-4) vs PPO (actor 147-64-32-16-4, critic 147-64-32-16-1), ReLU,
  in three curriculum stages with Optuna candidates and best-policy carry-over; final held-out
  suite of seven cells (in distribution, denser trees, thicker trunks, farther targets, higher
  targets, ray noise, wind), 20 fixed layouts x 25 starts each, plus a development set.

algorithms:
  - kind: ppo
    actor: {hidden: [64, 32, 16], activation: relu}
    critic: {hidden: [64, 32, 16], activation: relu}
    num_envs: 16
    num_steps: 150                    # the paper's rollout length in stage 1 (200 in stages 2-3)
    num_minibatches: 5                # the paper: 5 in every test
    update_epochs: 4
    total_timesteps: 50000
    log_std_init: -1.0                # std 0.37 at the start (default 0: std 1.0 stayed ~1 all run)
  - kind: reinforce                   # Monte-Carlo policy gradient, single policy network
    actor: {hidden: [64, 32, 16], activation: relu}
    num_envs: 10                      # episodes per update
    max_steps: 200                    # the paper: 200 (stage 1), 250 (stages 2-3)
    num_episodes: 250
    baseline: mean
    norm_adv: true
    normalize_obs: true
    std: 0.3

# Search within the trials a stage has: Optuna's defaults (TPE's 10 random start-up trials, the
# median pruner from the 6th trial) never act in stages of 4 and 2 trials. Stages 1-2: TPE
# models slots 2-3 on slots 0-1 (n_startup_trials 2) and the median pruner compares them with
# slots 0-1 from their second evaluation on (both make slots 2-3 wait for 0-1 under --jobs; with
# two algorithms the two processes still run side by side, and these stages are short). PPO
# reports at the same steps in every trial; REINFORCE's evaluation steps depend on its episode
# lengths, so Optuna's median (taken at equal steps) rarely has a REINFORCE trial to compare.
# Stage 3 has 2 trials: declared random (TPE would be random there too, and a median of one
# trial would make slot 1 wait for slot 0: the two 2.5M-step trials would run one after the
# other), no pruning. Ties of the select metric are broken by the deterministic evaluation
# return, then the training return (the issue: two REINFORCE trials at 0 % success, -100 and
# -35, and slot order carried the -100 one).
curriculum:
  stages:
    # Stage 1 (Tables 2-6): forward/backward only, target straight ahead.
    - name: open_field
      overrides:
        actions.locked: [throttle, roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 5], high: [24, 0, 5]}
        termination.max_steps: 200
      trials: 4
      budgets:
        ppo: {total_timesteps: 50000}         # the paper: 50,000
        reinforce: {num_episodes: 250}        # the paper: 250 episodes of <= 200 steps
      search:
        ppo: &ppo_search                      # covers Tables 4, 9 and 14
          num_steps: {kind: fixed, value: 150}
          learning_rate: {kind: log_uniform, low: 3.5e-5, high: 8.0e-4}
          gamma: {kind: uniform, low: 0.85, high: 0.99}
          gae_lambda: {kind: uniform, low: 0.80, high: 0.98}
          clip_coef: {kind: uniform, low: 0.12, high: 0.28}
          ent_coef: {kind: uniform, low: 0.01, high: 0.08}
          vf_coef: {kind: uniform, low: 0.44, high: 1.0}
          max_grad_norm: {kind: uniform, low: 0.14, high: 0.76}
          num_minibatches: {kind: fixed, value: 5}
        reinforce: &reinforce_search          # covers Tables 2, 7 and 12
          max_steps: {kind: fixed, value: 200}
          learning_rate: {kind: log_uniform, low: 1.7e-4, high: 9.6e-4}
          gamma: {kind: uniform, low: 0.82, high: 0.98}
          std: {kind: uniform, low: 0.1, high: 0.92}
      eval_every: 10000
      eval_episodes: 20
      sampler: {kind: tpe, n_startup_trials: 2}
      pruner: {kind: median, n_startup_trials: 2, n_warmup_steps: 20000}   # from the 2nd eval
      select: &select                         # performance and stability, then the returns
        metric: eval/success_rate
        mode: max
        last_k: 2
        tie_breakers:
          - {metric: eval/episodic_return, mode: max}
          - {metric: charts/episodic_return, mode: max}
      carry: best
    # Stage 2 (Tables 7-11): adds the vertical axis, target ahead at a varying height.
    - name: vertical
      overrides:
        actions.locked: [roll, yaw_rate]
        scenario.target.spawn: {kind: uniform_box, low: [12, 0, 2], high: [24, 0, 10]}
      trials: 4
      budgets:
        ppo: {total_timesteps: 130000}        # the paper: 65,000 (x2: 65k left 60 % out of bounds)
        reinforce: {num_episodes: 260}        # the paper: 260 episodes of <= 250 steps
      search:
        ppo:
          <<: *ppo_search
          num_steps: {kind: fixed, value: 200}
        reinforce:
          <<: *reinforce_search
          max_steps: {kind: fixed, value: 250}
      eval_every: 26000
      eval_episodes: 20
      sampler: {kind: tpe, n_startup_trials: 2}
      pruner: {kind: median, n_startup_trials: 2, n_warmup_steps: 52000}   # from the 2nd eval
      select: *select
      carry: best
    # Stage 3 (Tables 12-16): trees in a new random layout every episode, all four channels.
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
        ppo: {total_timesteps: 2500000}       # the paper: 65,000 (x38: 1M steps reached 65-83 %
        reinforce: {num_episodes: 260}        #   in the unseen test, 1.5-2.5M 91-98 %); REINFORCE: 260
      search:
        ppo:                                  # narrowed around Table 14 (tests 1 and 2), so
          <<: *ppo_search                     # that 2 trials cannot draw a hopeless setting
          num_steps: {kind: fixed, value: 200}
          learning_rate: {kind: log_uniform, low: 3.0e-4, high: 8.0e-4}   # 4.17e-4, 5.76e-4
          gae_lambda: {kind: uniform, low: 0.80, high: 0.95}              # 0.843, 0.862
          clip_coef: {kind: uniform, low: 0.12, high: 0.25}               # 0.127, 0.211
          ent_coef: {kind: uniform, low: 0.01, high: 0.02}                # 0.0125, 0.0130
          max_grad_norm: {kind: uniform, low: 0.40, high: 0.70}           # 0.421, 0.641
        reinforce:
          <<: *reinforce_search
          max_steps: {kind: fixed, value: 250}
      eval_every: 125000                      # 20 evaluations of a PPO trial (REINFORCE: one at
      eval_episodes: 30                       #   its end when its episodes end early)
      sampler: {kind: random}                 # 2 trials: no model to fit (see above)
      pruner: {kind: none}
      select: *select

# The evaluation protocol (final_suite.md beside this file says why each cell is there).
# Development set: what every choice made while building the study was checked on. Final
# held-out suite: run once at the end; its cells differ from training in ways the policy can
# perceive (training: 4-12 trees of radius 0.3-0.6 m in x 4..30 m, targets x 14..30 m at
# height 2-10 m, starts x -2..2 m, no sensor noise, no wind). Every cell has fixed tree layouts
# (each its own layout seed, derived from the evaluation seed and the cell's name) with start
# and target draws around each; intervals are bootstraps over layouts (and over the 3 training
# seeds), never a binomial interval over episodes that share a layout.
evaluation:
  deterministic: true
  repeat_seeds: [1, 2, 3]
  trajectories: 5
  scenarios:
    # --- final held-out suite: 20 layouts x 25 starts each ---
    - {name: in_distribution, set: final, episodes: 500, layouts: 20}
    - name: dense_trees                 # 14-18 trees (training: 4-12)
      set: final
      episodes: 500
      layouts: 20
      overrides: {scenario.obstacles.count: [14, 18]}
    - name: thick_trunks                # trunk radius 0.7-1.0 m (training: 0.3-0.6 m)
      set: final
      episodes: 500
      layouts: 20
      overrides: {scenario.obstacles.radius: [0.7, 1.0]}
    - name: far_targets                 # starts 10-14 m further back: 24-44 m to the target
      set: final                        #   (training: 12-32 m)
      episodes: 500
      layouts: 20
      overrides:
        scenario.agents.uav.spawn: {kind: uniform_box, low: [-14, -4, 3], high: [-10, 4, 7]}
    - name: high_targets                # targets 11-14 m high (training: 2-10 m)
      set: final
      episodes: 500
      layouts: 20
      overrides:
        scenario.target.spawn: {kind: uniform_box, low: [14, -12, 11], high: [30, 12, 14]}
    - name: ray_noise                   # Gaussian noise of 5 % of the range on every ray reading
      set: final
      episodes: 500
      layouts: 20
      overrides: {sensors.0.noise_std: 0.05}
    - name: wind                        # 2 m/s crosswind with 1 m/s gusts (training: still air)
      set: final
      episodes: 500
      layouts: 20
      overrides: {scenario.wind: {constant: [0.0, 2.0, 0.0], gust_std: 1.0, gust_tau: 2.0}}
    # --- development set ---
    - {name: in_distribution_dev, set: development, episodes: 100, layouts: 10}
    - name: mirrored                    # the old "unseen" test: training rotated by 180 degrees,
      set: development                  #   which egocentric sensors cannot tell apart
      spec: test_unseen.yaml
      episodes: 100
      layouts: 10

report:
  title: "Sujecki & Frąszczak (Sensors 2026) reproduced: REINFORCE vs PPO, three stages"
  paper:
    source: "Sujecki & Frąszczak, Sensors 26(8) 2436 (2026), Tables 3, 5, 6, 8, 10, 11, 13, 15-17"
    evaluation:
      ppo: {successes: 71, success_rate: 0.71}
      reinforce: {successes: 10, success_rate: 0.10}
    stages:
      # The selected tests: REINFORCE test 2, 2, 2; PPO test 2, 2, 1 (Tables 6, 11, 16).
      open_field:
        ppo: {charts/episodic_return: 3.8658, charts/episode_length: 110.20}
        reinforce: {charts/episodic_return: 1.5712, charts/episode_length: 200.0}
      vertical:
        ppo: {charts/episodic_return: 1.2742, charts/episode_length: 143.78}
        reinforce: {charts/episodic_return: -0.5285, charts/episode_length: 250.0}
      trees:
        ppo: {charts/episodic_return: 1.1669, charts/episode_length: 79.55}
        reinforce: {charts/episodic_return: -1.018, charts/episode_length: 210.93}
