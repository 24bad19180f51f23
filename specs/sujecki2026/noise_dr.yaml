# The quadrotor study's PPO trained with per-episode ray-noise randomisation (issue 9, finding 4):
# in the trees stage every env draws its ray noise std anew at each reset, uniform in [0, 0.08]
# of the ray reading's normalised units. A ray's distance element is distance / max_length, so
# noise_std 0.05 is 5 % of the 30 m range (1.5 m); the noise is added to every element of a
# ray's reading (its one-hot tag and miss flag too), as a noisy range sensor's filter would see.
# Everything else (stages, search, selection, budgets, test) is study.yaml; REINFORCE is
# switched off (enabled: false), its noise-free numbers are the study's.
#   uavspec run specs/sujecki2026/noise_dr.yaml --jobs 2
#   python runners/sujecki2026_noise.py --checkpoint ppo=... --checkpoint ppo_noise_dr=...
extends: study.yaml
name: sujecki2026-noise-dr
description: >
  The quadrotor study's PPO with the ray sensor's noise std drawn per env at each reset,
  uniform in [0, 0.08] of the ray range, in the trees stage; evaluated against noise level.
overrides:
  algorithms.reinforce.enabled: false
  # The trees stage's overrides of study.yaml, plus the randomised ray noise.
  curriculum.stages.trees.overrides:
    scenario.obstacles.count: [4, 12]
    scenario.obstacles.region_x: [4, 30]
    scenario.obstacles.region_y: [-14, 14]
    scenario.target.spawn: {kind: uniform_box, low: [14, -12, 2], high: [30, 12, 10]}
    scenario.agents.uav.spawn: {kind: uniform_box, low: [-2, -4, 3], high: [2, 4, 7]}
    scenario.agents.uav.face_target: true
    scenario.agents.uav.yaw_deg: [-20, 20]
    sensors.0.noise_std: {dist: uniform, low: 0.0, high: 0.08}
