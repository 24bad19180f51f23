# A goal names a body the game does not have.
# expect: scenario.agents.0.goal_choice.goals.1.body:16
# expect-message: did you mean 'escort'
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
          - {name: escort, body: escrot}
    - name: escort
      dynamics: {kind: fixed_wing_planar, control: heading}
      spawn: {kind: fixed, position: [-25000, 0, 5000]}
sensors: [{kind: imu}]
rewards: {terms: [{kind: time_penalty}]}
outcomes: [{kind: time_limit, winner: tie}]
algorithms: [{kind: maddpg}]
