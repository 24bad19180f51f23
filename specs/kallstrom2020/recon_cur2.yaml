# Källström & Heintz (2020), reconnaissance, curriculum Cur2 (Table I): the area radius R is
# drawn per episode, uniformly from [5,5], [5,10], [10,15], [10,20] km, switching at
# episodes 0/10k/30k/45k of the paper's 50,000. Here the switches come at the same fractions of
# the run's env steps (20 %, 60 %, 90 % of 400,000), the last interval to the end.
# Tested at 5, 10 and 20 km (recon_base.yaml).
#   uavspec run specs/kallstrom2020/recon_cur2.yaml
extends: recon_base.yaml
name: kallstrom2020_recon_cur2
description: Källström & Heintz (2020) reconnaissance, trained with curriculum Cur2 over R.
curriculum:
  stages:
    - name: main
      trials: 1
      sampler: {kind: random}
      pruner: {kind: none}
      eval_episodes: 20
      select: {metric: eval/aircraft/episodic_return, mode: max}
      parameter_schedule:
        - {path: scenario.parameters.R, low: 5000.0, high: 5000.0, until_step: 80000}
        - {path: scenario.parameters.R, low: 5000.0, high: 10000.0, until_step: 240000}
        - {path: scenario.parameters.R, low: 10000.0, high: 15000.0, until_step: 360000}
        - {path: scenario.parameters.R, low: 10000.0, high: 20000.0}
