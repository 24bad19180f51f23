# zone_penalty in a spec without zones.
# expect: rewards.terms.0.kind:17
# expect-message: zone_penalty reads scenario.zones, which this spec lacks
name: tiny_planar
seed: 1
scenario:
  world: {shape: planar, x: [-10000, 10000], y: [-10000, 10000], altitude: 3000}
  target: {spawn: {kind: fixed, position: [5000, 0]}, radius: 500.0}
  agents:
    - name: uav
      dynamics: {kind: fixed_wing_planar}
      spawn: {kind: fixed, position: [-5000, 0]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: zone_penalty
      weight: 1.0
termination: {max_steps: 100}
