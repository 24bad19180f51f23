# Fewer rays: 5 azimuths (30 degrees apart) instead of 9, on the same 3 layers: 15 rays,
# 75 + 8 + 4 = 87 observations.
extends: protocol.yaml
name: sujecki2026-ablation-fewer-rays
overrides:
  sensors.rays.rays_per_direction: 2
  evaluation.overrides: {sensors.rays.rays_per_direction: 2}
