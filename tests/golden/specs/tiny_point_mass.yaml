# A tiny seeded two-stage study for the golden tests: a point mass flies to a target 3-5 m
# away (stage near), then 5-8 m away (stage far). PPO, 2 trials per stage, carry-over.
name: golden_tiny
seed: 11
description: Golden-test study; a few thousand steps per trial, not a learning benchmark.
scenario:
  world: {shape: box, x: [-12, 12], y: [-12, 12], ceiling: 10}
  target:
    spawn: {kind: annulus, center: [0, 0], radius: [3, 5], height: [2, 3]}
    radius: 1.0
  physics: {dt: 0.05, action_repeat: 2}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 3.0}
      spawn: {kind: uniform_box, low: [-0.5, -0.5, 2], high: [0.5, 0.5, 3]}
sensors:
  - {kind: target_relative}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
    - {kind: target_reached, weight: 5.0}
    - {kind: ground_collision, weight: 5.0}
    - {kind: out_of_bounds, weight: 5.0}
    - {kind: time_penalty, weight: 0.01}
termination: {max_steps: 40}
algorithms:
  - kind: ppo
    num_envs: 4
    num_steps: 32
    num_minibatches: 2
    update_epochs: 2
    total_timesteps: 2048
    actor: {hidden: [16]}
    critic: {hidden: [16]}
curriculum:
  stages:
    - name: near
      trials: 2
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 1.0e-4, high: 3.0e-3}
      sampler: {kind: random}
      pruner: {kind: none}
      eval_every: 1024
      eval_episodes: 8
      select: {metric: eval/episodic_return, mode: max, last_k: 1}
    - name: far
      overrides:
        scenario.target.spawn.radius: [5, 8]
      trials: 2
      search:
        ppo:
          learning_rate: {kind: log_uniform, low: 1.0e-4, high: 3.0e-3}
      sampler: {kind: random}
      pruner: {kind: none}
      eval_every: 1024
      eval_episodes: 8
      select: {metric: eval/episodic_return, mode: max, last_k: 1}
evaluation:
  episodes: 10
  num_envs: 5
  trajectories: 2
