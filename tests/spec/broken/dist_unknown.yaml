# A distribution that does not exist (wind gusts).
# expect: scenario.wind.gust_std.dist:8
# expect-message: unknown dist 'unifrom'; did you mean 'uniform'? (known: choice, normal, uniform)
name: tiny
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  wind: {gust_std: {dist: unifrom, low: 0, high: 1}}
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
