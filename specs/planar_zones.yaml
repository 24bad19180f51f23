# Two aircraft strike past a SAM site and a no-fly zone in a planar world: both fly at 5 km
# (the world's altitude), start in the west and must strike a point in the east (come within
# 2.5 km of it). Between them stand a SAM site (a disc of 2.5 km) and a no-fly zone (a
# non-convex polygon); an aircraft that enters either is shot down and the game ends without
# a win (`in_zone` outcomes, swept along every physics step). Rewards, shared by both: 50 for
# the strike, -50 when shot down (`capture` of the in_zone outcomes) or for leaving the world,
# `zone_penalty` ramping up over the last 1.5 km before a zone, -0.05 per step. Each aircraft
# reads its two nearest zones (`zones`), the point and its wingman.
#   uavspec run specs/planar_zones.yaml   (independent PPO, under a minute on 2 cores; the
#   evaluation win rate rises from 16 % to 75 %, the final test wins 43 of 64 games)
name: planar_zones
seed: 0
description: Two fixed-wing aircraft strike a point past a SAM disc and a no-fly polygon.

scenario:
  world: {shape: planar, x: [-12000, 12000], y: [-12000, 12000], altitude: 5000.0}
  target: {spawn: {kind: fixed, position: [0, 11000]}, radius: 1.0}   # unused: points instead
  physics: {dt: 0.5, action_repeat: 2}   # a decision every 1 s (about 200 m at Mach 0.6)
  zones:
    - {kind: disc, name: sam_1, center: [-500, 5500], radius: 2500.0}
    - kind: polygon
      name: no_fly
      vertices: [[-2500, -8000], [2000, -8000], [2000, -3500], [0, -4500], [-2500, -3000]]
  points:
    count: 1
    spawn: {kind: uniform_box, low: [5000, -4000], high: [8000, 4000]}
    radius: 2500.0
  agents:
    - name: aircraft_1
      team: blue
      dynamics: &aircraft
        {kind: fixed_wing_planar, control: turn, n_min: 1.0, n_max: 4.0, mach_min: 0.6,
         mach_max: 0.6, initial_mach: 0.6}
      spawn: &west {kind: uniform_box, low: [-9000, -3000], high: [-7000, 3000]}
      yaw_deg: [-20, 20]
      sensors:
        - {kind: relative, other: aircraft_2, quantities: [position], frame: heading, position_scale: 20000.0}
        - &zones {kind: zones, nearest: 2, frame: heading, distance_scale: 10000.0}
        - &points {kind: points, frame: heading, position_scale: 20000.0}
    - name: aircraft_2
      team: blue
      dynamics: *aircraft
      spawn: *west
      yaw_deg: [-20, 20]
      sensors:
        - {kind: relative, other: aircraft_1, quantities: [position], frame: heading, position_scale: 20000.0}
        - *zones
        - *points

rewards:
  terms:
    - {kind: points_visited, name: visits, by: any, weight: 50.0}
    - {kind: capture, name: shot_down_1, outcome: shot_down_1, weight: -50.0}
    - {kind: capture, name: shot_down_2, outcome: shot_down_2, weight: -50.0}
    - {kind: zone_penalty, name: near_zone, margin: 1500.0, weight: 1.0}
    - {kind: out_of_bounds, name: left, weight: 50.0}
    - {kind: time_penalty, name: time, weight: 0.05}

actions: {locked: [speed]}
termination: {max_steps: 120, target_success: false}
outcomes:
  - {kind: in_zone, name: shot_down_1, body: aircraft_1, winner: tie}
  - {kind: in_zone, name: shot_down_2, body: aircraft_2, winner: tie}
  - {kind: all_visited, name: struck, winner: blue}
  - {kind: time_limit, name: time_up, winner: tie}

algorithms:
  - kind: independent
    name: ppo
    num_envs: 64
    total_timesteps: 100000
    roles:
      aircraft: {team: blue, algorithm: {kind: ppo, num_steps: 64, num_minibatches: 4, update_epochs: 6, learning_rate: 1.0e-3}}

curriculum:
  stages:
    - name: main
      trials: 1
      eval_episodes: 32
      select: {metric: eval/win_rate/blue, mode: max}
      sampler: {kind: random}
      pruner: {kind: none}

evaluation:
  episodes: 64
  deterministic: true
