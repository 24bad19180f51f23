# Quickstart: a quadrotor in an open field flies to a target 8-14 m away.
# Validate:  uavspec validate specs/quickstart.yaml      Train: uavspec train specs/quickstart.yaml --algo ppo
# Study:     uavspec run specs/quickstart.yaml   (two stages, 2 PPO trials each, ~30 s on 2 cores)
name: quickstart
seed: 0
description: Open-field target reach with a quadrotor on velocity set-points (no obstacles).

scenario:
  world: {shape: box, x: [-20, 20], y: [-20, 20], ground: 0.0, ceiling: 15.0}
  target:
    spawn: {kind: annulus, center: [0, 0], radius: [8, 14], height: [2, 6]}
    radius: 1.5
  physics: {dt: 0.02, action_repeat: 5}          # 10 decisions per second
  agents:
    - name: uav
      dynamics: {kind: quadrotor, control: velocity, max_speed_xy: 5.0, max_speed_z: 2.0}
      spawn: {kind: uniform_box, low: [-1, -1, 3], high: [1, 1, 4]}
      yaw_deg: [-180, 180]

sensors:
  - {kind: target_relative}
  - {kind: imu}
  - {kind: altitude}
  - {kind: previous_action}

rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
    - {kind: target_reached, weight: 20.0, time_bonus: 1.0}
    - {kind: ground_collision, weight: 20.0}
    - {kind: out_of_bounds, weight: 20.0}
    - {kind: time_penalty, weight: 0.01}

termination: {max_steps: 200}

algorithms:
  - kind: ppo
    num_envs: 64
    num_steps: 32
    num_minibatches: 4
    update_epochs: 4
    total_timesteps: 40000
  - kind: reinforce                    # Monte-Carlo policy gradient with a mean baseline
    num_envs: 16
    max_steps: 200
    baseline: mean
    norm_adv: true
    normalize_obs: true
    total_timesteps: 150000

# Stage 1 is easier (closer targets, no yaw), stage 2 is the full scenario above. Every trial of
# stage 2 starts from the selected (best) trial of stage 1; both algorithms get the same
# training seed in each trial slot (a controlled comparison, as in the quadrotor paper).
curriculum:
  stages:
    - name: near
      overrides:
        scenario.target.spawn.radius: [4, 8]
        actions.locked: [yaw_rate]
      trials: 2
      budget: {total_timesteps: 40000}
      budgets: {reinforce: {total_timesteps: 100000}}
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 5.0e-4, high: 2.0e-3}
        reinforce:
          learning_rate: {kind: log_uniform, low: 1.0e-3, high: 3.0e-3}
      eval_every: 8192
      eval_episodes: 32
      select: {metric: eval/success_rate, mode: max, last_k: 2}
      carry: best
    - name: full
      trials: 2
      budget: {total_timesteps: 40000}
      budgets: {reinforce: {total_timesteps: 100000}}
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 3.0e-4, high: 1.0e-3}
        reinforce:
          learning_rate: {kind: log_uniform, low: 5.0e-4, high: 2.0e-3}
      eval_every: 8192
      eval_episodes: 32
      select: {metric: eval/success_rate, mode: max, last_k: 2}

# The final test: 100 episodes with targets further out than in training (12-16 m).
evaluation:
  overrides:
    scenario.target.spawn.radius: [12, 16]
  episodes: 100
  deterministic: true

report:
  title: Quickstart study (open-field target reach)
