# box 2d spawn: refused at load time.
# expect: scenario.agents.0.spawn.position:12
# expect-message: needs a height in a box world
name: tiny_planar
seed: 1
scenario:
  world: {shape: box, x: [-10000, 10000], y: [-10000, 10000], ceiling: 5000}
  target: {spawn: {kind: fixed, position: [5000, 0, 100]}, radius: 500.0}
  agents:
    - name: uav
      dynamics: {kind: fixed_wing_planar}
      spawn: {kind: fixed, position: [-5000, 0]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 1.0
termination: {max_steps: 100}
