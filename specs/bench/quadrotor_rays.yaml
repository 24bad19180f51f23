# Benchmark: a quadrotor on attitude commands in a forest, seen through 27 rays (150 observations).
# Used by runners/bench_env.py; also a valid training spec (uavspec validate specs/bench/quadrotor_rays.yaml).
name: bench_quadrotor_rays
seed: 0
description: Target reach through random trees with ray perception (27 rays x 5 + 15 = 150 observations).

scenario:
  world: {shape: box, x: [-25, 25], y: [-25, 25], ground: 0.0, ceiling: 15.0}
  target:
    spawn: {kind: annulus, center: [0, 0], radius: [10, 18], height: [2, 6]}
    radius: 1.5
  obstacles: {count: 20, radius: [0.3, 0.6], height: [6, 12]}
  physics: {dt: 0.02, action_repeat: 5}          # 10 decisions per second
  agents:
    - name: uav
      dynamics: {kind: quadrotor, control: attitude}
      spawn: {kind: uniform_box, low: [-1, -1, 3], high: [1, 1, 4]}
      yaw_deg: [-180, 180]

sensors:
  # 9 azimuths (centre, 4 each side up to 70 deg) x 3 layers = 27 rays, 5 numbers each = 135
  - {kind: rays, rays_per_direction: 4, max_ray_degrees: 70, elevations_deg: [-20, 0, 20], max_length: 20}
  - {kind: imu}                # 10
  - {kind: target_relative}    # 4
  - {kind: altitude}           # 1

rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
    - {kind: target_reached, weight: 20.0, time_bonus: 1.0}
    - {kind: ground_collision, weight: 20.0}
    - {kind: obstacle_collision, weight: 20.0}
    - {kind: out_of_bounds, weight: 20.0}
    - {kind: time_penalty, weight: 0.01}

termination: {max_steps: 300}

algorithms:
  - kind: ppo
    num_envs: 64
    num_steps: 64
    total_timesteps: 1000000
