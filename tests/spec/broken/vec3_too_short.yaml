# A position needs three coordinates.
# expect: scenario.agents.0.spawn.position:12
# expect-message: needs a height in a box world
name: tiny
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
      spawn: {kind: fixed, position: [0, 2]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
