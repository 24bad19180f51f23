# One theta per game needs one preference: shared preferences must be equal.
# expect: scenario.agents.1.rewards.scalarisation.preference:27
# expect-message: a shared preference must equal every other agent's
name: shared
seed: 1
scenario:
  world: {shape: box, x: [-50000, 50000], y: [-50000, 50000], ceiling: 10000}
  target: {spawn: {kind: fixed, position: [0, 0, 5000]}, radius: 1.0}
  agents:
    - name: strike
      dynamics: {kind: fixed_wing_planar, control: heading}
      spawn: {kind: fixed, position: [-20000, 0, 5000]}
      rewards:
        terms:
          - {kind: time_penalty, name: time, objective: time}
          - {kind: time_penalty, name: safe, objective: safe}
        scalarisation:
          preference: {first: time, second: safe, range: [0.2, 0.8], shared: true}
    - name: escort
      dynamics: {kind: fixed_wing_planar, control: heading}
      spawn: {kind: fixed, position: [-25000, 0, 5000]}
      rewards:
        terms:
          - {kind: time_penalty, name: time, objective: time}
          - {kind: time_penalty, name: safe, objective: safe}
        scalarisation:
          preference: {first: time, second: safe, range: [0.1, 0.9], shared: true}
sensors: [{kind: imu}]
outcomes: [{kind: time_limit, winner: tie}]
algorithms: [{kind: maddpg}]
