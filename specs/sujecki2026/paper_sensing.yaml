# The study with the paper's sensing exactly: rays and IMU, no target bearing (the target is
# seen only when a ray hits it): 135 + 8 = 143 observations. Everything else is study.yaml.
#   uavspec run specs/sujecki2026/paper_sensing.yaml --jobs 2
extends: study.yaml
name: sujecki2026-paper-sensing
description: >
  The quadrotor study with rays and IMU only (143 observations, the paper's sensing), the same
  stages, search, selection, budgets and evaluation scenarios as study.yaml.
sensors:
  - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
  - {kind: imu, include_yaw: false}
evaluation:                          # the study's scenarios, with the paper's sensing
  overrides:
    sensors:
      - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
      - {kind: imu, include_yaw: false}
