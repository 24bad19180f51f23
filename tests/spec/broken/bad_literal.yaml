# A world shape that does not exist.
# expect: scenario.world.shape:7
# expect-message: expected one of 'box', 'cylinder', 'planar', got 'boxx'; did you mean 'box'?
name: tiny
seed: 1
scenario:
  world: {shape: boxx,
           x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
