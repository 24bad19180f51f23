# Källström & Heintz (2020), "Agent coordination in air combat simulation using multi-agent deep
# reinforcement learning", the reconnaissance task: the base of recon_fix*.yaml (fixed area
# radius R) and recon_cur*.yaml (R drawn per episode from intervals that switch, Table I).
# Two aircraft spawn on the edge of the circle of radius R; 3 points of interest are drawn
# uniformly inside it; an aircraft within 1 km of a point visits it (50 per point, -1 per step,
# for each aircraft); the episode ends when every point is visited, or after 300 steps.
#   uavspec run specs/kallstrom2020/recon_fix10.yaml     (or recon_fix5, recon_fix20, recon_cur1-3)
# Choices where the paper is silent: Mach 0.6 (the speed is not stated; the speed channel is
# locked), decisions every 1 s in two physics steps, altitude 5 km, the world a 200 km square:
# from the edge of the largest area (20 km) an aircraft flies at most 61 km in 300 s, so none
# can leave it (an aircraft that left the world would stop paying -1 per step: leaving would
# pay better than searching).
#
# The budget (the paper: 50,000 episodes per run, about 15M env steps): 400,000 env steps per
# run (1/37), trained twice as often as the original MADDPG code (a gradient step per agent
# every 50 env steps instead of 100) so that fewer episodes are used harder; the curricula
# switch at the paper's fractions of the run (recon_cur*.yaml). reports/kallstrom2020/ argues
# it and shows what it changes.
name: kallstrom2020_recon
seed: 0
description: >
  Källström & Heintz (2020) reconnaissance, 2 aircraft, 3 points of interest in a circle of
  radius R.

scenario:
  world: {shape: box, x: [-100000, 100000], y: [-100000, 100000], ground: 0.0, ceiling: 10000.0}
  target: {spawn: {kind: fixed, position: [0, 0, 9000]}, radius: 1.0}  # unused: points instead
  physics: {dt: 0.5, action_repeat: 2}   # a decision every 1 s
  parameters: {R: 10000.0}                # the area's radius [m]: one value per env and episode
  points:
    count: 3
    spawn: {kind: annulus, center: [0, 0], radius: [0, R], height: [5000, 5000]}
    radius: 1000.0
  agents:
    - name: aircraft_1
      team: blue
      dynamics: &aircraft
        {kind: fixed_wing_planar, control: turn, n_min: 2.0, n_max: 4.0, mach_min: 0.6,
         mach_max: 0.6, initial_mach: 0.6}
      spawn: &edge {kind: annulus, center: [0, 0], radius: [R, R], height: [5000, 5000]}
      yaw_deg: [-180, 180]
      sensors:
        - {kind: relative, other: aircraft_2, quantities: [position], frame: heading, position_scale: 20000.0, stack: 4}
        - &points {kind: points, frame: heading, position_scale: 20000.0, stack: 4}
        - &own {kind: imu, velocity_scale: 408.0, stack: 4}
    - name: aircraft_2
      team: blue
      dynamics: *aircraft
      spawn: *edge
      yaw_deg: [-180, 180]
      sensors:
        - {kind: relative, other: aircraft_1, quantities: [position], frame: heading, position_scale: 20000.0, stack: 4}
        - *points
        - *own

# Table/Section IV: 50 per point visited (by either aircraft: a shared reward), -1 per step.
rewards:
  terms:
    - {kind: points_visited, name: visits, by: any, weight: 50.0}
    - {kind: time_penalty, name: time, weight: 1.0}

actions: {locked: [speed]}
termination: {max_steps: 300, target_success: false}
outcomes:
  - {kind: all_visited, name: searched, winner: blue}
  - {kind: time_limit, name: time_up, winner: tie}

# MADDPG (the paper's method for this task): gamma 0.95, Adam 1e-2, 2 x 64 ReLU (the paper);
# the rest the original MADDPG code's defaults, but for train_every (see the budget above).
algorithms:
  - kind: maddpg
    name: maddpg
    num_envs: 128
    total_timesteps: 400000   # the paper trains 50,000 episodes per run (about 15M steps)
    train_every: 50
    roles:
      aircraft: {team: blue}    # one actor for both aircraft, a critic each

curriculum:
  stages:
    - name: main
      trials: 1
      sampler: {kind: random}
      pruner: {kind: none}
      eval_episodes: 20
      select: {metric: eval/aircraft/episodic_return, mode: max}

# Table II: the trained aircraft at R = 5, 10 and 20 km, 1000 test games each (the paper's
# 1000 evaluations), the same games for every variant.
evaluation:
  episodes: 1000
  num_envs: 500
  deterministic: true
  scenarios:
    - {name: r5km, overrides: {scenario.parameters.R: 5000.0}, set: final}
    - {name: r10km, overrides: {scenario.parameters.R: 10000.0}, set: final}
    - {name: r20km, overrides: {scenario.parameters.R: 20000.0}, set: final}
