# PPO against REINFORCE on the quickstart study: the comparison of the quadrotor paper, small.
# Both algorithms run the same two stages with matched seeds (trial slot k of a stage trains
# with the same seed for both). REINFORCE gets more env steps per trial (its updates are
# whole-episode Monte-Carlo and need more samples) and still learns little at this budget.
# Run: uavspec run specs/quickstart_compare.yaml   (about 1 min on 2 cores)
extends: quickstart.yaml
name: quickstart-compare
algorithms:
  - {kind: ppo, num_envs: 64, num_steps: 32, num_minibatches: 4, update_epochs: 4, total_timesteps: 40000}
  - {kind: reinforce, num_envs: 32, max_steps: 200, total_timesteps: 150000}
overrides:
  curriculum.stages.near.budgets: {reinforce: {total_timesteps: 150000}}
  curriculum.stages.near.search.reinforce:
    learning_rate: {kind: log_uniform, low: 1.0e-3, high: 5.0e-3}
  curriculum.stages.full.budgets: {reinforce: {total_timesteps: 150000}}
  curriculum.stages.full.search.reinforce:
    learning_rate: {kind: log_uniform, low: 1.0e-3, high: 3.0e-3}
report:
  title: PPO vs REINFORCE on the quickstart study
