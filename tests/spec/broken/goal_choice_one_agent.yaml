# A goal choice is a tuple action, which only games play (the one-agent env takes Boxes).
# expect: scenario.agents.0.goal_choice:13
# expect-message: played by the multi-agent game only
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
          - {name: also_target, body: target}
sensors: [{kind: imu}]
rewards: {terms: [{kind: time_penalty}]}
