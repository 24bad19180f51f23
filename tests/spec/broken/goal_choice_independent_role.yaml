# Independent roles (one-agent learners) take Box actions: a goal choice is MADDPG's.
# expect: algorithms.0.roles.strike:27
# expect-message: independent roles take Box actions
name: goals
seed: 1
scenario:
  world: {shape: box, x: [-50000, 50000], y: [-50000, 50000], ceiling: 10000}
  target: {spawn: {kind: fixed, position: [0, 0, 5000]}, radius: 1.0}
  agents:
    - name: strike
      dynamics: {kind: fixed_wing_planar, control: heading}
      spawn: {kind: fixed, position: [-20000, 0, 5000]}
      goal_choice:
        goals:
          - {name: target, body: target}
          - {name: escort, body: escort}
    - name: escort
      dynamics: {kind: fixed_wing_planar, control: heading}
      spawn: {kind: fixed, position: [-25000, 0, 5000]}
sensors: [{kind: imu}]
rewards: {terms: [{kind: time_penalty}]}
outcomes: [{kind: time_limit, winner: tie}]
algorithms:
  - kind: independent
    name: ddpg
    roles:
      strike: {agents: [strike], algorithm: {kind: ddpg}}
      escort: {agents: [escort], algorithm: {kind: ddpg}}
