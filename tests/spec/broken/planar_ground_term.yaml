# planar ground term: refused at load time.
# expect: rewards.terms.0.kind:19
# expect-message: ground_collision is not for a planar world
name: tiny_planar
seed: 1
scenario:
  world: {shape: planar, x: [-10000, 10000], y: [-10000, 10000], altitude: 3000}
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
    - kind: ground_collision
      weight: 1.0
termination: {max_steps: 100}
