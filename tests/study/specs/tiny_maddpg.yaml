# tiny_game.yaml with one MADDPG entry: both agents learn with centralised critics.
name: tiny_maddpg
seed: 0
description: 1-vs-1 pursuit and evasion, point masses on world-frame velocity set-points.

scenario:
  world: {shape: box, x: [-20, 20], y: [-20, 20], ground: 0.0, ceiling: 12.0}
  # The scenario needs a target; this game does not use it (no outcome or reward names it).
  target: {spawn: {kind: fixed, position: [0, 0, 11.5]}, radius: 0.1}
  physics: {dt: 0.05, action_repeat: 2}          # 10 decisions per second
  agents:
    - name: pursuer
      team: pursuers
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 6.0}
      spawn: {kind: uniform_box, low: [-15, -15, 3], high: [-10, -10, 6]}
      sensors:
        - {kind: relative, other: evader, quantities: [position, velocity], frame: world}
        - {kind: position}
        - {kind: velocity_world}
      rewards:
        terms:
          - {kind: team_outcome, win: 1.0, loss: -1.0, tie: 0.0, weight: 10.0}
          - {kind: closing_speed, other: evader, max_speed: 10.5, weight: 0.5}
          - {kind: ground_collision, weight: 10.0}
          - {kind: out_of_bounds, weight: 10.0}
    - name: evader
      team: evaders
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 4.5}
      spawn: {kind: uniform_box, low: [10, 10, 3], high: [15, 15, 6]}
      sensors:
        - {kind: relative, other: pursuer, quantities: [position, velocity], frame: world}
        - {kind: position}
        - {kind: velocity_world}
      rewards:
        terms:
          - {kind: team_outcome, win: 1.0, loss: -1.0, tie: 0.0, weight: 10.0}
          - {kind: closing_speed, other: pursuer, max_speed: 10.5, weight: -0.5}
          - {kind: ground_collision, weight: 10.0}
          - {kind: out_of_bounds, weight: 10.0}

# Every agent names its own sensors and rewards; these spec-wide ones are the defaults.
sensors:
  - {kind: time_fraction}
rewards:
  terms:
    - {kind: time_penalty, weight: 0.0}

termination: {max_steps: 200}                    # 20 s

outcomes:
  - {kind: proximity, name: capture, between: [pursuer, evader], within: 2.0, winner: pursuers}
  - {kind: time_limit, name: escape, winner: evaders}

algorithms:
  - kind: maddpg
    name: maddpg
    num_envs: 8
    total_timesteps: 1024
    log_every: 256
    learning_starts: 256
    batch_size: 64
    actor: {hidden: [16]}
    critic: {hidden: [16]}

curriculum:
  stages:
    - name: near
      overrides:
        scenario.agents.1.spawn: {kind: uniform_box, low: [-5, -5, 3], high: [0, 0, 6]}
      trials: 2
      search:
        maddpg:
          actor_lr: {kind: log_uniform, low: 1.0e-3, high: 1.0e-2}
      eval_every: 512
      eval_episodes: 8
      select: {metric: eval/win_rate/pursuers, mode: max}
      sampler: {kind: random}
      pruner: {kind: none}
      carry: best
    - name: full
      trials: 1
      eval_every: 512
      eval_episodes: 8
      select: {metric: eval/pursuer/episodic_return, mode: max}
      sampler: {kind: random}
      pruner: {kind: none}

evaluation:
  episodes: 16
