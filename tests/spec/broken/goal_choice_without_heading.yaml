# A goal choice drives the heading channel: dynamics without one are refused.
# expect: scenario.agents.0.dynamics:11
# expect-message: sets the dynamics' 'heading' channel
name: goals
seed: 1
scenario:
  world: {shape: box, x: [-50000, 50000], y: [-50000, 50000], ceiling: 10000}
  target: {spawn: {kind: fixed, position: [0, 0, 5000]}, radius: 1.0}
  agents:
    - name: strike
      dynamics: {kind: fixed_wing_planar, control: turn}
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
algorithms: [{kind: maddpg}]
