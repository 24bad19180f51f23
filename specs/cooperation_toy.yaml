# A cooperative toy task on which MADDPG's centralised critics beat independent DDPG: a hidden
# goal (measured below: clearly on average and on most seeds, not on every seed).
# Two point masses start together at the origin; a goal is drawn on a ring 5-7 m around them.
# The *scout* sees the goal but flies at 1.5 m/s (at most 3.75 m in the 25 decisions, 2.5 s:
# it cannot lead the way there) and is paid only for the follower's approach; the *follower*
# flies at 5 m/s and is paid for its own approach, but is blind to the goal: it sees only the
# scout (offset and relative velocity) and its own velocity. The team wins when the follower
# passes within 1 m of the goal (on any physics step) before the time limit. The scout must
# show the way by its motion and the follower must read it.
#
# What the centralised critics buy (our reading): the follower's critic
# Q(o_scout, o_follower, a_scout, a_follower) reads the goal through the scout's observation,
# so its actor is pushed toward the goal from the first updates and learns to read whatever
# the scout's motion tells; the scout's critic reads the follower's offset and, through its
# target, the follower's current policy, so showing the way is credited to the scout.
# Independent DDPG (`centralised: false`, everything else identical: seed, budget, networks,
# learning rates) gives the scout a critic Q(o_scout, a_scout) that never sees the follower it
# is paid for, and the follower one that must find a goal it never sees in a scout that does
# not yet signal (the buffer keeps every step of the partner's earlier, uninformative
# behaviour).
#
# Measured (the two entries below, 60,000 game steps each, 200 deterministic evaluation games
# per training seed; eval/win_rate/blue, then the return, the follower's approach summed over
# the game [m]):
#   seed       0     1     2     3     4     5     6     7     8     9    10    11
#   MADDPG  .795  .435  .380  .715  .660  .520  .505  .335  .565  .670  .540  .625
#   DDPG    .115  .485  .035  .130  .115  .125  .215  .330  .205  .115  .035  .185
#   seed      12    13    14    15                                                  mean
#   MADDPG  .565  .435  .370  .690                                                  .550
#   DDPG    .410  .005  .230  .230                                                  .185
#   return: MADDPG 4.31-5.04 on every seed; DDPG 1.18-4.62 (above 4.2 on seeds 1, 7, 12, 14).
# MADDPG is ahead on 15 of the 16 seeds (seed 1: .435 against .485; seed 7 by .005); DDPG
# stays at or below .25 on 13 of them, but on three (1, 7, 12) it wins .33-.49 (MADDPG
# .34-.57 there). So the gap is clear on average and on most seeds, not on every one. On the
# shared, loaded 2-core machine that measured it a run took 23-54 s;
# tests/algos/test_maddpg_cooperation.py runs seed 0 of both (45-50 s). Dropped on the way
# (win rates, same learner settings at 40,000 steps): a fast scout (5 m/s) and goals in a
# 14 m square, paid for its own approach (seed 0: MADDPG .79, DDPG .63) or only for the
# follower's (seeds 0-7: MADDPG .38-.92, DDPG .17-.45); the same with the follower spawned
# apart (seeds 0-1: .63-.74 against .31-.37); a fast scout with these ring goals (seeds 0-1:
# .63-.65 against .29-.59); a slow scout with square goals (seeds 0-5: .50-.67 against
# .07-.39); this spec at 40,000 steps (seeds 0-11: .28-.73 against .04-.48).
# Run: uavspec run specs/cooperation_toy.yaml  (both algorithms, matched seeds).
name: cooperation_toy
seed: 0
description: A hidden goal that one point mass sees and the other must reach (MADDPG vs DDPG).

scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ground: 0.0, ceiling: 10.0}
  # The goal: a landmark that ends no agent's episode (the outcome `reached` decides).
  target: {spawn: {kind: annulus, radius: [5, 7], height: [5, 5]}, radius: 0.5}
  physics: {dt: 0.05, action_repeat: 2}          # 10 decisions per second
  agents:
    - name: scout
      team: blue
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 1.5}
      spawn: {kind: uniform_box, low: [-0.5, -0.5, 5], high: [0.5, 0.5, 5]}
      sensors:
        - {kind: relative, name: to_goal, other: target, quantities: [position], frame: world,
           position_scale: 10.0}
        - {kind: velocity_world}
      rewards:
        terms:   # the follower's approach to the goal [m per decision], not the scout's own
          - {kind: distance_progress, between: [follower, target], scale: 1.0}
    - name: follower
      team: blue
      dynamics: {kind: point_mass, control: velocity, frame: world, max_speed: 5.0}
      spawn: {kind: uniform_box, low: [-0.5, -0.5, 5], high: [0.5, 0.5, 5]}
      sensors:   # no goal: only the scout
        - {kind: relative, name: to_scout, other: scout, quantities: [position, velocity],
           frame: world, position_scale: 10.0}
        - {kind: velocity_world}
      rewards:
        terms:
          - {kind: distance_progress, between: [self, target], scale: 1.0}

# Every agent names its own sensors and rewards; these spec-wide ones are the defaults.
sensors:
  - {kind: velocity_world}
rewards:
  terms:
    - {kind: distance_progress, between: [self, target], scale: 1.0}

actions: {locked: [vz, yaw_rate]}                # level flight: the task is planar
termination: {max_steps: 25, target_success: false}

outcomes:
  - {kind: proximity, name: reached, between: [follower, target], within: 1.0, winner: blue}
  - {kind: time_limit, name: timeout, winner: tie}

# The same learner twice: centralised critics (MADDPG) and own-observation critics (DDPG).
# Both critics learn the team's reward (shared_reward: the sum of the two agents').
algorithms:
  - kind: maddpg
    name: maddpg
    num_envs: 16
    total_timesteps: 60000
    shared_reward: true
    batch_size: 256
    learning_starts: 2000
    train_every: 24                              # 2,500 updates in 60,000 game steps
    eval_episodes: 200
  - kind: maddpg
    name: ddpg
    num_envs: 16
    total_timesteps: 60000
    shared_reward: true
    batch_size: 256
    learning_starts: 2000
    train_every: 24
    eval_episodes: 200
    centralised: false

curriculum:
  stages:
    - name: main
      trials: 1
      eval_every: 10000
      eval_episodes: 200
      select: {metric: eval/win_rate/blue, mode: max, last_k: 1}
      sampler: {kind: random}
      pruner: {kind: none}

evaluation:
  episodes: 200
  deterministic: true
  repeat_seeds: [1, 2, 3]
