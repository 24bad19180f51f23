# No target rays: the rays see ground and trees only (27 x 4 = 108); the target is known from
# its bearing and distance alone: 108 + 8 + 4 = 120 observations.
extends: protocol.yaml
name: sujecki2026-ablation-no-target-rays
overrides:
  sensors.rays.tags: [ground, obstacle]
  evaluation.overrides: {sensors.rays.tags: [ground, obstacle]}
