# No target bearing: the paper's sensing exactly, rays (which see the target only when one
# hits it, up to 30 m) and IMU, no target offset or distance: 135 + 8 = 143 observations.
extends: protocol.yaml
name: sujecki2026-ablation-no-target-bearing
sensors:
  - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
  - {kind: imu, include_yaw: false}
evaluation:
  spec: ../test_unseen.yaml
  episodes: 100
  deterministic: true
  overrides:
    sensors:
      - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
      - {kind: imu, include_yaw: false}
