# An unclosed flow sequence: the parser notices it lines later; the message names where it began.
# expect: :8
# expect-message: while parsing a flow sequence that started on line 7, column 10
name: tiny
seed: 1
scenario:
  world: [shape, box
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
