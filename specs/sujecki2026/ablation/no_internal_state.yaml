# No internal state: no IMU (attitude, rates, velocity); rays and target bearing only:
# 135 + 4 = 139 observations.
extends: protocol.yaml
name: sujecki2026-ablation-no-internal-state
sensors:
  - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
  - {kind: target_relative, frame: heading}
evaluation:
  spec: ../test_unseen.yaml
  episodes: 100
  deterministic: true
  overrides:
    sensors:
      - {kind: rays, rays_per_direction: 4, max_ray_degrees: 60, elevations_deg: [0, -20, -45], max_length: 30.0, tags: [ground, obstacle, target], cast_radius: 0.5}
      - {kind: target_relative, frame: heading}
