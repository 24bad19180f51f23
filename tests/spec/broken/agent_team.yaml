# A team: multi-team scenarios are not simulated yet.
# expect: scenario.agents.0.team:11
# expect-message: teams are not supported yet
name: tiny
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      team: red
      dynamics: {kind: point_mass}
      spawn: {kind: fixed, position: [0, 0, 2]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 100}
