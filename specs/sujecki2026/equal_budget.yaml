# REINFORCE vs PPO at equal env steps per stage (issue 9, finding 5): study.yaml gives PPO
# 50k / 130k / 2.5M steps and REINFORCE the paper's 250 / 260 / 260 episodes (at most 50k /
# 65k / 65k steps, about 53k in the trees stage). Here REINFORCE trains for PPO's steps in every
# stage; everything else (search, selection, carry-over, unseen-scenario test) is study.yaml.
# PPO is switched off (enabled: false): its run would be study.yaml's, number for number.
#   uavspec run specs/sujecki2026/equal_budget.yaml --jobs 2
# A REINFORCE trial ends at the first update (a batch of whole episodes) at or past its
# total_timesteps; steps are those the envs simulate, counted like PPO's (num_envs per vector
# step, including the steps an env idles after its episode ended until the batch's longest
# episode ends). losses/grad_norm, losses/grad_variance and losses/grad_snr in each trial's
# TensorBoard log show how noisy its gradient is beside the return curve.
extends: study.yaml
name: sujecki2026-equal-budget
description: >
  The quadrotor study with REINFORCE given PPO's env steps in every stage (50k / 130k / 2.5M),
  so that the comparison is at equal budgets.

overrides:
  algorithms.ppo.enabled: false
  algorithms.reinforce.num_episodes: null           # the budget is total_timesteps only
  curriculum.stages.open_field.budgets:
    ppo: {total_timesteps: 50000}
    reinforce: {total_timesteps: 50000}
  curriculum.stages.vertical.budgets:
    ppo: {total_timesteps: 130000}
    reinforce: {total_timesteps: 130000}
  curriculum.stages.trees.budgets:
    ppo: {total_timesteps: 2500000}
    reinforce: {total_timesteps: 2500000}
