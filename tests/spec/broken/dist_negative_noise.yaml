# A noise std distribution that can draw negative values.
# expect: sensors.0.noise_std:15
# expect-message: every value drawn must be >= 0, but uniform[-0.1, 0.1] can draw values in [-0.1, 0.1]
name: tiny
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
sensors:
  - kind: time_fraction
    noise_std: {dist: uniform, low: -0.1, high: 0.1}
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
