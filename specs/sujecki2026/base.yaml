# Sujecki & Frąszczak (Sensors 2026): quadrotor decision support, REINFORCE vs PPO.
# The shared scenario of every stage: a bounded area with ground, a target, an operational
# radius and a mission time limit; GNSS-denied sensing (rays + internal state, no position).
# The stage files (open_field, vertical, trees, test_unseen) extend this one.
name: sujecki2026-base
seed: 2026
description: >
  Quadrotor with cascaded PID in a cylindrical operational area; ML-Agents-style ray perception
  for ground, trees and target plus IMU and target bearing; the 14 reward terms of the paper.

scenario:
  world: {shape: cylinder, center: [0, 0], radius: 40.0, ground: 0.0, ceiling: 25.0}
  obstacles: {count: 0, radius: [0.3, 0.6], height: [8, 14], min_spacing: 3.0, keep_out: 4.0, trigger_margin: 1.0}
  target:
    spawn: {kind: fixed, position: [18, 0, 5]}
    radius: 1.5
  physics: {dt: 0.02, action_repeat: 5}             # Unity's 50 Hz fixed step, decision period 5
  agents:
    - name: uav
      # throttle, roll, pitch, yaw_rate: the paper's throttle/attitude channels over a cascaded PID
      dynamics: {kind: quadrotor, control: attitude, max_tilt_deg: 25.0, throttle_range: 0.5}
      spawn: {kind: fixed, position: [0, 0, 5]}
      yaw_deg: [0, 0]

# 9 azimuths x 3 elevation layers = 27 rays x (3 tags + miss + distance) = 135, plus 8 IMU values
# and 4 of target offset/distance: 147 observations (the paper: 146, rays + internal state; its
# agent sees the target through the rays only: ablation/no_target_bearing.yaml is that sensing).
# The rays are sphere casts of radius 0.5 m, ML-Agents' default "Sphere Cast Radius": with thin
# rays 15 degrees apart a 1 m trunk slips between two of them from 4 m on (8 m with the ball).
sensors:
  - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
  - {kind: imu, include_yaw: false}
  - {kind: target_relative, frame: heading}

actions: {locked: []}

# The 14 terms of Table 1 / Section 2.5, in the paper's order (plus out_of_bounds); weights are ours (the paper
# tunes them experimentally and does not publish them). Raised against the first pass for the
# trees stage: leave_radius 1 -> 4, obstacle_trigger 0.1 -> 0.5, obstacle_collision 20 -> 50, and
# approach/moving_away saturating at 4 m/s instead of 6 (slower, safer flight between trees).
rewards:
  terms:
    - {kind: throttle_reversal, weight: 0.05, threshold: 0.5}
    - {kind: height_alignment, weight: 0.02, tolerance: 1.0}
    - {kind: height_deviation, weight: 0.05, threshold: 3.0, scale: 5.0}
    - {kind: throttle_usage, weight: 0.005}
    - {kind: accumulated_rotation, weight: 0.05, limit_rad: 6.2832}
    - {kind: approach_target, mode: progress, weight: 0.5, max_speed: 4.0}   # full reward at 4 m/s
    - {kind: moving_away, mode: progress, weight: 0.5, max_speed: 4.0}
    - {kind: below_min_height, weight: 0.1, min_height: 1.0}
    - {kind: leave_radius, weight: 4.0, radius: 35.0}
    - {kind: timeout, weight: 5.0}
    - {kind: target_reached, weight: 50.0, time_bonus: 1.0}
    - {kind: obstacle_trigger, weight: 0.5}                # per step within trigger_margin of a tree
    - {kind: ground_collision, weight: 20.0}
    - {kind: obstacle_collision, weight: 50.0}             # a crash costs as much as the target earns
    # Not one of the paper's 14: our world has a ceiling (25 m), and leaving through it ended an
    # episode for free; policies learned to escape upwards from dense trees. It costs a crash now.
    - {kind: out_of_bounds, weight: 50.0}

termination: {max_steps: 250}
