# A dropout probability from an unclipped normal: it can draw outside [0, 1].
# expect: sensors.0.dropout:15
# expect-message: every value drawn must be >= 0 and <= 1, but normal(mean 0.1, std 0.05) can draw values in [-inf, inf] (clip it with low and/or high)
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
    dropout: {dist: normal, mean: 0.1, std: 0.05}
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
