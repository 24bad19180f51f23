# Benchmark: a point mass on velocity commands in an open field (the cheapest dynamics).
# Used by runners/bench_env.py; also a valid training spec.
name: bench_point_mass
seed: 0
description: Open-field target reach with a point mass on velocity set-points (no obstacles).

scenario:
  world: {shape: box, x: [-20, 20], y: [-20, 20], ground: 0.0, ceiling: 15.0}
  target:
    spawn: {kind: annulus, center: [0, 0], radius: [8, 14], height: [2, 6]}
    radius: 1.5
  physics: {dt: 0.1, action_repeat: 1}           # 10 decisions per second
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity}
      spawn: {kind: uniform_box, low: [-1, -1, 3], high: [1, 1, 4]}
      yaw_deg: [-180, 180]

sensors:
  - {kind: target_relative}
  - {kind: velocity_world}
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
    num_envs: 32
    num_steps: 64
    total_timesteps: 150000
