# planar ceiling: refused at load time.
# expect: scenario.world:7
# expect-message: a planar world has no ceiling
name: tiny_planar
seed: 1
scenario:
  world: {shape: planar, x: [-10000, 10000], y: [-10000, 10000], altitude: 3000, ceiling: 5000}
  target: {spawn: {kind: fixed, position: [5000, 0]}, radius: 500.0}
  zones:
    - {kind: disc, name: sam, center: [0, 3000], radius: 1000}
  agents:
    - name: uav
      dynamics: {kind: fixed_wing_planar}
      spawn: {kind: fixed, position: [-5000, 0]}
sensors:
  - kind: zones
rewards:
  terms:
    - kind: zone_penalty
      weight: 1.0
termination: {max_steps: 100}
