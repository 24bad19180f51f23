# Two agents: not simulated yet, so refused rather than compiled into a one-agent env.
# expect: scenario.agents.1:13
# expect-message: several agents are not supported yet
name: tiny
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass}
      spawn: {kind: fixed, position: [0, 0, 2]}
    - name: wingman
      dynamics: {kind: point_mass}
      spawn: {kind: fixed, position: [1, 0, 2]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
