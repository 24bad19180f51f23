# planar bow tie zone: refused at load time.
# expect: scenario.zones.0:10
# expect-message: edges 0 and 2 intersect
name: tiny_planar
seed: 1
scenario:
  world: {shape: planar, x: [-10000, 10000], y: [-10000, 10000], altitude: 3000}
  target: {spawn: {kind: fixed, position: [5000, 0]}, radius: 500.0}
  zones:
    - {kind: polygon, name: sam, vertices: [[0, 0], [2000, 2000], [2000, 0], [0, 3000]]}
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
