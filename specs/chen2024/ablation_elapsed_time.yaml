# Chen et al. (2024), Eq. 33 read the other way: R_t = -(time since the game began) [s] at every
# decision, not the step's duration. A game's time reward is then -T^2 / (2 dt) (-2,525 over a
# 50 s overtime) and with gamma 0.9 ending the game pays more than playing on after about 5 s:
# a loss is -100, playing on from t costs about 10 t + 45. Trained with the original rewards
# otherwise, one seed; the report shows what the drones learn.
#   uavspec run specs/chen2024/ablation_elapsed_time.yaml
extends: original.yaml
name: chen2024_ablation_elapsed_time
description: >
  Chen et al. (2024) attacker/defender, original rewards with Eq. 33 read as minus the elapsed
  time at every step.
overrides:
  scenario.agents.defender.rewards.terms.5: {kind: elapsed_time, name: time, weight: -1.0}
  scenario.agents.attacker.rewards.terms.5: {kind: elapsed_time, name: time, weight: -1.0}
  report.title: Chen et al. (2024) attacker/defender, Eq. 33 as minus the elapsed time
