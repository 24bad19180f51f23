# A point mass on velocity set-points weaving through random trees to a target.
name: point-mass-forest
seed: 7
description: 3D point mass with quadratic drag, ray perception, random trees every episode.
scenario:
  world: {shape: box, x: [-25, 25], y: [-25, 25], ceiling: 15}
  obstacles: {count: [5, 12], radius: [0.3, 0.6], height: [6, 12], min_spacing: 2.5, keep_out: 3.0}
  target:
    spawn: {kind: annulus, center: [0, 0], radius: [10, 18], height: [2, 6]}
    radius: 1.5
  physics: {dt: 0.05, action_repeat: 2}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 5.0, drag: 0.05}
      spawn: {kind: uniform_box, low: [-1, -1, 2], high: [1, 1, 4]}
      face_target: true
sensors:
  - {kind: rays, rays_per_direction: 3, max_ray_degrees: 60, elevations_deg: [0, -30], max_length: 15, tags: [ground, obstacle, target]}
  - {kind: target_relative}
  - {kind: imu}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0, max_speed: 5.0}
    - {kind: target_reached, weight: 20.0}
    - {kind: obstacle_collision, weight: 20.0}
    - {kind: ground_collision, weight: 20.0}
    - {kind: out_of_bounds, weight: 20.0}
    - {kind: time_penalty, weight: 0.01}
termination: {max_steps: 200}
algorithms:
  - {kind: ppo, num_envs: 32, num_steps: 64, total_timesteps: 200000}
