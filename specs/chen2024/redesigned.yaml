# Chen et al. (2024), Section 6: the reward redesign (Eqs. 37-40), retrained from scratch. The
# exponential distance terms become linear per-axis distances (sum_i |P_i|, the bars lost in
# the printed equations):
#   attacker: -sum_i |P_i,AT| (37)  + sum_i |P_i,DA| (39)
#   defender: -sum_i |P_i,DA| (38)  + sum_i |P_i,AT| (40)
# "The other reward functions remained unchanged." Everything else is original.yaml.
#   uavspec run specs/chen2024/redesigned.yaml --set seed=1
# The final test adds the paper's changed start (Fig. 16, changed_start.yaml) to the start the
# drones were trained from.
extends: original.yaml
name: chen2024_redesigned
description: >
  Chen et al. (2024) attacker/defender capture the flag, redesigned distance rewards
  (Eqs. 37-40), retrained from scratch; tested from the training start and a changed start.
overrides:
  scenario.agents.defender.rewards.terms.0: {kind: axis_distance, name: dis_DA, between: [self, attacker], weight: -1.0}  # (38)
  scenario.agents.defender.rewards.terms.1: {kind: axis_distance, name: dis_AT, between: [attacker, target], weight: 1.0} # (40)
  scenario.agents.attacker.rewards.terms.0: {kind: axis_distance, name: dis_AT, between: [self, target], weight: -1.0}    # (37)
  scenario.agents.attacker.rewards.terms.1: {kind: axis_distance, name: dis_DA, between: [defender, self], weight: 1.0}   # (39)
  report.title: Chen et al. (2024) attacker/defender, redesigned rewards
evaluation:
  episodes: 500
  num_envs: 100
  deterministic: false
  trajectories: 5
  scenarios:
    - {name: paper_start, set: final}
    - {name: changed_start, spec: changed_start.yaml, set: final}
