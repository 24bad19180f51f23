# 1-vs-1 pursuit and evasion with point masses: the pursuer (6 m/s) must come within 2 m of the
# evader (4.5 m/s) before the time limit; otherwise the evader's team wins. An agent that crashes
# or leaves the world loses the game for its team (`eliminated`, termination.elimination).
# Study: uavspec run specs/pursuit_1v1.yaml  (both sides learn with PPO at the same time, in the
# same games; 2 trials, about a minute on 2 cores). Play it with uavspec.envs.game.BatchedGame
# (N games at once), uavspec.envs.multi_vector.GameVectorEnv (autoreset) or
# uavspec.envs.parallel.UavParallelEnv (PettingZoo).
name: pursuit_1v1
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

# Independent learners: each role is a PPO learner of its own; both train at the same time in
# the same 64 games. The game sets each learner's num_envs and budget.
algorithms:
  - kind: independent
    name: ppo_vs_ppo
    num_envs: 64
    total_timesteps: 100000
    roles:
      pursuer:
        agents: [pursuer]
        algorithm: &ppo {kind: ppo, num_steps: 32, num_minibatches: 4, update_epochs: 8, log_std_init: -0.5}
      evader:
        agents: [evader]
        algorithm: *ppo

curriculum:
  stages:
    - name: main
      trials: 2
      search:
        ppo_vs_ppo:
          roles.pursuer.algorithm.learning_rate: {kind: log_uniform, low: 1.0e-3, high: 3.0e-3}
          roles.evader.algorithm.learning_rate: {kind: log_uniform, low: 1.0e-3, high: 3.0e-3}
      eval_every: 20000
      eval_episodes: 64
      select: {metric: eval/win_rate/pursuers, mode: max, last_k: 2}
      sampler: {kind: random}
      pruner: {kind: none}

evaluation:
  episodes: 200
  deterministic: true
