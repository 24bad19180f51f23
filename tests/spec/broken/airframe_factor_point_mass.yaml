# Airframe factors on dynamics that do not carry them.
# expect: scenario.agents.0.mass_scale:13
# expect-message: point_mass dynamics have no airframe factors: mass_scale must be 1, but got uniform[0.8, 1.2]
name: tiny
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
      mass_scale: {dist: uniform, low: 0.8, high: 1.2}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
