# Benchmark: specs/pursuit_1v1.yaml with velocity-controlled quadrotors (the full rigid body,
# rotor lag and cascaded PID of `kind: quadrotor`) in place of the point masses. Used by
# runners/bench_game.py; a game of several agents, load it with
# load_spec(path, several_agents=True).
name: bench_pursuit_1v1_quadrotor
seed: 0
description: 1-vs-1 pursuit and evasion, quadrotors on velocity set-points (heading frame).

scenario:
  world: {shape: box, x: [-20, 20], y: [-20, 20], ground: 0.0, ceiling: 12.0}
  # The scenario needs a target; this game does not use it (no outcome or reward names it).
  target: {spawn: {kind: fixed, position: [0, 0, 11.5]}, radius: 0.1}
  physics: {dt: 0.02, action_repeat: 5}          # 10 decisions per second
  agents:
    - name: pursuer
      team: pursuers
      dynamics: {kind: quadrotor, control: velocity, max_speed_xy: 6.0, max_speed_z: 2.0}
      spawn: {kind: uniform_box, low: [-15, -15, 3], high: [-10, -10, 6]}
      sensors:
        - {kind: relative, other: evader, quantities: [position, velocity], frame: world}
        - {kind: position}
        - {kind: velocity_world}
      rewards:
        terms:
          - {kind: closing_speed, other: evader, max_speed: 11.0, weight: 1.0}
          - {kind: time_penalty, weight: 0.01}
    - name: evader
      team: evaders
      dynamics: {kind: quadrotor, control: velocity, max_speed_xy: 5.0, max_speed_z: 2.0}
      spawn: {kind: uniform_box, low: [10, 10, 3], high: [15, 15, 6]}
      sensors:
        - {kind: relative, other: pursuer, quantities: [position, velocity], frame: world}
        - {kind: position}
        - {kind: velocity_world}
      rewards:
        terms:
          - {kind: closing_speed, other: pursuer, max_speed: 11.0, weight: -1.0}
          - {kind: ground_collision, weight: 10.0}
          - {kind: out_of_bounds, weight: 10.0}

sensors:
  - {kind: time_fraction}
rewards:
  terms:
    - {kind: time_penalty, weight: 0.0}

termination: {max_steps: 200}                    # 20 s

outcomes:
  - {kind: proximity, name: capture, between: [pursuer, evader], within: 1.0, winner: pursuers}
  - {kind: time_limit, name: escape, winner: evaders}
