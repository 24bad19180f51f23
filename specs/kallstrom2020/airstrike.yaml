# Källström & Heintz (2020), "Agent coordination in air combat simulation using multi-agent deep
# reinforcement learning", the airstrike with adjustable risk taking (Section IV-B): a strike
# aircraft flies to a defended target, escorted by an aircraft whose jammer (60 deg field of
# view) should hold the strike aircraft and the target in view. The game ends when the strike
# aircraft is within 10 km of the target, or after 300 decisions of 1 s.
#   uavspec run specs/kallstrom2020/airstrike.yaml
#
# Reward (Eqs. 6-15), one vector [safe, time, tgt] shared by both aircraft (each agent's reward
# is the same number, computed from the same bodies: `follower` / `by` name the escort):
#   safe = form + align,  form = -0.2 d_form [km] (d_form = |p_escort - p_ref|, p_ref 5 km behind
#          the strike aircraft on its line to the target), align = 0.5 (fov - d_s - d_tgt) / fov
#          when the strike aircraft and the target are both in the jammer's cone, else 0;
#   time = -1 per step;  tgt = d(t-1) - d(t) [km], d the strike aircraft's distance to target;
#   r = theta time + (1 - theta) safe + tgt, theta ~ U[0.2, 0.8] per game (one theta for both
#   aircraft: `shared`), observed by both policies.
# The air defence is scenery: it sits at the target and shoots nothing down. The paper's reward
# has no kill model (its threat enters only through align: the jammer should cover the strike
# aircraft's approach), so neither does this spec: no agent can be lost to it.
#
# Actions (Eq. 16): a tuple, a goal (Discrete) x a commanded speed (Box, -1..1 = Mach 0.4..1.2),
# the goal flown by the heading autopilot (goal_choice). The paper gives each aircraft two goals
# (the strike aircraft: its escort or the target; the escort: its reference point or the
# target); the escort here may also fly at the strike aircraft itself.
#
# Choices where the paper is silent: decisions every 1 s in two physics steps, altitude 5 km,
# the target at the origin, the strike aircraft starting 45-55 km west of it and the escort
# within 20 km of that area, headings uniform, load factors up to 4 g, a 200 km square world.
# Observations (the paper's list): own heading and speed (imu), the other aircraft's position
# and velocity, the target's position, theta. p_ref is not a separate reading: it is a function
# of the strike aircraft's and the target's positions, which both aircraft observe.
name: kallstrom2020_airstrike
seed: 0
description: >
  Källström & Heintz (2020) airstrike: a strike aircraft and its jamming escort trade time
  against safety by a preference theta.

scenario:
  world: {shape: planar, x: [-100000, 100000], y: [-100000, 100000], altitude: 5000.0}
  target: {spawn: {kind: fixed, position: [0, 0, 5000]}, radius: 1.0}  # the defended target
  physics: {dt: 0.5, action_repeat: 2}   # a decision every 1 s
  agents:
    - name: strike
      team: blue
      dynamics: &aircraft
        {kind: fixed_wing_planar, control: heading, n_min: 1.0, n_max: 4.0, mach_min: 0.4,
         mach_max: 1.2, initial_mach: 0.8}
      spawn: {kind: uniform_box, low: [-55000, -10000, 5000], high: [-45000, 10000, 5000]}
      yaw_deg: [-180, 180]
      goal_choice:
        goals:
          - {name: target, body: target}
          - {name: escort, body: escort}
      sensors:
        - {kind: relative, name: to_escort, other: escort, quantities: [position, velocity], frame: heading,
           position_scale: 50000.0, velocity_scale: 408.0}
        - &to_target {kind: relative, name: to_target, other: target, quantities: [position], frame: heading,
                      position_scale: 100000.0}
        - &own {kind: imu, velocity_scale: 408.0}
    - name: escort
      team: blue
      dynamics: *aircraft
      spawn: {kind: uniform_box, low: [-65000, -20000, 5000], high: [-35000, 20000, 5000]}
      yaw_deg: [-180, 180]
      goal_choice:
        goals:
          - {name: p_ref, body: strike, behind: 5000.0, toward: target}
          - {name: strike, body: strike}
          - {name: target, body: target}
      sensors:
        - {kind: relative, name: to_strike, other: strike, quantities: [position, velocity], frame: heading,
           position_scale: 50000.0, velocity_scale: 408.0}
        - *to_target
        - *own

# One reward for both aircraft (Eqs. 6-15); distances in km (scale 1000 m), as the paper's.
rewards:
  terms:
    - {kind: formation, name: form, objective: safe, between: [strike, target], follower: escort,
       behind: 5000.0, scale: 1000.0, weight: -0.2}
    - {kind: jammer_alignment, name: align, objective: safe, between: [strike, target], by: escort,
       fov_deg: 60.0, weight: 0.5}
    - {kind: time_penalty, name: time, objective: time, weight: 1.0}
    - {kind: distance_progress, name: tgt, objective: tgt, between: [strike, target],
       scale: 1000.0, weight: 1.0}
  scalarisation:
    preference: {first: time, second: safe, range: [0.2, 0.8], fixed: {tgt: 1.0}, shared: true}
    observe: true

termination: {max_steps: 300, target_success: false}
outcomes:
  - {kind: proximity, name: reached, between: [strike, target], within: 10000.0, winner: blue}
  - {kind: time_limit, name: time_up, winner: tie}

# MADDPG (the paper's method) and independent DDPG (its baseline: the same learners with critics
# that see their own agent only), both with Gumbel-softmax goal heads and tanh speed heads:
# gamma 1.0, Adam 1e-2, 2 x 64 ReLU (the paper); the rest the original MADDPG code's defaults.
# The reward is already shared (each aircraft's is the same number): shared_reward would double it.
algorithms:
  - kind: maddpg
    name: maddpg
    num_envs: 64
    total_timesteps: 500000   # about 3,300 games; the paper trains 50,000 episodes per run
    gamma: 1.0
    roles:
      strike: {agents: [strike]}
      escort: {agents: [escort]}
  - kind: maddpg
    name: ddpg
    num_envs: 64
    total_timesteps: 500000   # about 3,300 games; the paper trains 50,000 episodes per run
    gamma: 1.0
    centralised: false
    roles:
      strike: {agents: [strike]}
      escort: {agents: [escort]}

curriculum:
  stages:
    - name: main
      trials: 1
      sampler: {kind: random}
      pruner: {kind: none}
      eval_episodes: 20
      select: {metric: eval/strike/episodic_return, mode: max}

# Table III: the trained aircraft at theta = 0.2, 0.5 and 0.8, 1000 games each (as the paper);
# each cell reports every objective's sum per game (objectives_by_agent).
evaluation:
  episodes: 1000
  num_envs: 500
  deterministic: true
  scenarios:
    - {name: theta02, overrides: {rewards.scalarisation.preference.range: [0.2, 0.2]}, set: final}
    - {name: theta05, overrides: {rewards.scalarisation.preference.range: [0.5, 0.5]}, set: final}
    - {name: theta08, overrides: {rewards.scalarisation.preference.range: [0.8, 0.8]}, set: final}
