# Chen, Huang & Shen (2024), "Application of Deep Reinforcement Learning to Defense and Intrusion
# Strategies Using Unmanned Aerial Vehicles in a Versus Game", Drones 8(8):365 -- the 1-vs-1
# capture-the-flag game with the paper's first reward design (Eqs. 24-36). Both drones learn at
# the same time with SAC v1, one network set each.
#   make chen2024                    (the whole study: 2 reward designs x 3 seeds, the report)
#   uavspec run specs/chen2024/original.yaml --set seed=1
#
# Our reading of the paper, where its text is silent or garbled (reports/chen2024/README.md
# has the line-by-line comparison):
# - World: AirSim's NED frame, positions "in metres" with their minus signs lost; we use z up,
#   heights above the ground: defender (0, 0, 15), attacker (20, 20, 15), flag (10, 10, 10).
# - Dynamics: AirSim flies the velocity commands with its own controller; here a point mass
#   tracks a world-frame velocity set-point per axis (first-order, 4/s, at most 8 m/s^2). The
#   actions are the set-points in [-1, 1] m/s on x, y, z ("the global speed is controlled by
#   commands ... ranges from -1 to +1"). The fourth channel (yaw rate) is locked at 0.
# - Decisions every 0.5 s (not given); 50 s limit = 100 decisions.
# - Eqs. 24-27 read "exp 1 P_i 1" with the minus signs lost. Our reading: exp(1/|P_i|) - 1 for
#   the rewards of closing (24, 25) and -exp(1/|P_i|) for the penalties (26, 27): it fits the
#   tokens, the prose ("the penalty increases dramatically") and the Discussion's remark that
#   R_dis,AT^A "is always greater than zero". |P_i| is floored at 0.5 m (the capture bound):
#   the defender and the attacker start at the same height, where exp(1/0) is infinite.
# - Eqs. 28-31: +-5 (own goal) and +-3 (the other's goal) per axis by the sign of P_i * V_i,
#   i.e. whether the first body closes on the second along that axis (axis_closing).
# - Eq. 32: crash -100, win +100, fail -100, overtime -50 (team_outcome: a crash of one's own is
#   a loss of the game, -100 either way). Eq. 34: -0.1 sum_i |A_i|.
# - Eq. 33, R_t = -duration: read as the step's duration charged every step (-0.5 s per
#   decision), so that a game's time reward sums to minus its duration. The other reading, minus
#   the time since the start every step (kind: elapsed_time, weight: -1), sums to -T^2 / (2 dt)
#   and makes ending the game early pay more than playing on after about 5 s (trained as
#   ablation_elapsed_time.yaml; the report shows what the drones learn then).
# - Observations (Table 2, 17 values; the paper gives raw AirSim values, we scale them to order
#   1): defender relative to attacker (position / 10 m, velocity / 1 m/s), attacker relative to
#   the flag (same), the end code (1 crashed, 2 won, 3 lost, 4 overtime; 0 while playing), the
#   time since the start / 50 s, the own acceleration / 4 m/s^2.
name: chen2024_original
seed: 0
description: >
  Chen et al. (2024) attacker/defender capture the flag, original rewards (Eqs. 24-36), SAC v1
  for each drone, trained together for 500 games.

scenario:
  # Large enough that neither drone can leave it within 50 s (at most 1.73 m/s): the paper's
  # AirSim map has no walls; out of bounds never decides a game here.
  world: {shape: box, x: [-100, 120], y: [-100, 120], ground: 0.0, ceiling: 100.0}
  target: {spawn: {kind: fixed, position: [10, 10, 10]}, radius: 0.5}  # the flag
  physics: {dt: 0.05, action_repeat: 10}  # decisions every 0.5 s
  agents:
    - name: defender
      team: defenders
      dynamics: &drone
        {kind: point_mass, control: velocity, frame: world, max_speed: 1.0, velocity_gain: 4.0,
         max_accel: 8.0, drag: 0.0}
      spawn: {kind: fixed, position: [0, 0, 15]}
      rewards:
        terms:
          - {kind: axis_inverse_exp, name: dis_DA, between: [self, attacker], shift: 1.0}     # (24)
          - {kind: axis_inverse_exp, name: dis_AT, between: [attacker, target], weight: -1.0} # (27)
          - {kind: axis_closing, name: vel_DA, between: [self, attacker], value: 5.0}         # (29)
          - {kind: axis_closing, name: vel_AT, between: [attacker, target], value: 3.0, weight: -1.0} # (30)
          - &end {kind: team_outcome, name: end, win: 100.0, loss: -100.0, tie: -50.0}        # (32)
          - &time {kind: time_penalty, name: time, weight: 0.5}                               # (33)
          - &acc {kind: acceleration_magnitude, name: acc, weight: -0.1}                      # (34)
    - name: attacker
      team: attackers
      dynamics: *drone
      spawn: {kind: fixed, position: [20, 20, 15]}
      rewards:
        terms:
          - {kind: axis_inverse_exp, name: dis_AT, between: [self, target], shift: 1.0}       # (25)
          - {kind: axis_inverse_exp, name: dis_DA, between: [defender, self], weight: -1.0}   # (26)
          - {kind: axis_closing, name: vel_AT, between: [self, target], value: 5.0}           # (28)
          - {kind: axis_closing, name: vel_DA, between: [defender, self], value: 3.0, weight: -1.0} # (31)
          - *end
          - *time
          - *acc

# Table 2, the same 17 values for both drones.
sensors:
  - {kind: pair_relative, name: defender_vs_attacker, between: [attacker, defender],
     position_scale: 10.0, velocity_scale: 1.0}                     # states 1-6
  - {kind: pair_relative, name: attacker_vs_flag, between: [target, attacker],
     position_scale: 10.0, velocity_scale: 1.0}                     # states 7-12
  - {kind: game_end}                                                # state 13
  - {kind: time_fraction}                                           # state 14
  - {kind: acceleration, frame: world, acceleration_scale: 4.0}     # states 15-17

# Each drone names its own reward terms above; this spec-wide block is unused (no longer
# required: it stays so that the spec hash of the committed results in reports/chen2024 holds).
rewards: {terms: [{kind: time_penalty, weight: 0.0}]}

actions: {locked: [yaw_rate]}

termination:
  max_steps: 100            # 50 s: overtime
  target_success: false     # the flag is decided by the outcomes below, per axis
  crash_ground: true

# Table 1, tested in this order at the end of every physics step (the first that holds decides).
outcomes:
  - {kind: proximity, name: intercepted, between: [defender, attacker], within: [0.5, 0.5, 0.5], winner: defenders}
  - {kind: proximity, name: flag_captured, between: [attacker, target], within: [0.5, 0.5, 0.5], winner: attackers}
  - {kind: separation, name: attacker_driven_off, between: [attacker, target], beyond: 40.0, winner: defenders}
  - {kind: below_height, name: attacker_landed, body: attacker, height: 1.0, winner: defenders}
  - {kind: below_height, name: defender_landed, body: defender, height: 1.0, winner: attackers}
  - {kind: time_limit, name: overtime, winner: tie}

# Table 4 and Section 5: SAC v1 (a state-value network with a moving-average target, twin Q),
# one per drone, trained at the same time; ReLU; Adam 5e-4 for every network; gamma 0.9;
# rewards x10; random actions until the buffer holds a batch (the paper's batch: 10,000
# transitions, kept as learning_starts); 500 games.
# Changed for the 2-core budget: batches of 1,024 transitions, not 10,000. At 10,000 one update
# of the four 2 x 64 networks costs about 55 ms, so the 30-minute budget allowed one update per
# 16 transitions (about 1,500 per drone and run): the critics did not fit (Q loss ~1e4) and
# every test game ended by a landing. 1,024 allows 2 updates per 4 transitions (about 12,000).
# Not given, our choice: alpha 1 fixed (SAC v1's temperature, with the reward scale setting the
# balance), tau 0.005 (SAC v1), a 1e6 buffer (holds every transition of 500 games), 2 x 64
# hidden units (SAC v1 used 256), 4 games played at once.
algorithms:
  - kind: independent
    name: sac_vs_sac
    num_envs: 4
    total_games: 500
    total_timesteps: 1000000  # a cap the 500 games never reach (at most 50,000 game steps)
    log_every: 2000
    roles:
      defender:
        agents: [defender]
        algorithm: &sac
          kind: sac
          value_network: true
          autotune: false
          alpha: 1.0
          reward_scale: 10.0
          gamma: 0.9
          batch_size: 1024
          learning_starts: 10000
          buffer_size: 1000000
          policy_lr: 5.0e-4
          q_lr: 5.0e-4
          value_lr: 5.0e-4
          tau: 0.005
          policy_frequency: 1
          train_freq: 1
          gradient_steps: 2
          actor: {hidden: [64, 64], activation: relu}
          critic: {hidden: [64, 64], activation: relu}
      attacker:
        agents: [attacker]
        algorithm: *sac

curriculum:
  stages:
    - name: main
      trials: 1   # no search: the paper's hyperparameters; one trial, nothing to select
      eval_episodes: 20
      select: {metric: eval/win_rate/attackers, mode: max}
      sampler: {kind: random}
      pruner: {kind: none}

# The paper's test: 500 games of the trained drones. From a fixed start, mean actions would
# play one game 500 times: the drones sample their actions (SAC's stochastic policy).
evaluation:
  episodes: 500
  num_envs: 100
  deterministic: false
  trajectories: 5

report:
  title: Chen et al. (2024) attacker/defender, original rewards
