extends: pbdb.yaml
name: song2023_pbdb_hot
description: "clip2-PPO, PB-n + DB-n, large updates (learning rate x10, 8 epochs): the regime where the dual clip binds"
# The main variant's updates are small (2 epochs at 3e-4): ratios hardly pass tau = 3, so the
# dual clip set 4.4e-6 of the losses and clip and clip2 made nearly the same updates. Ten times
# the learning rate and four times the epochs push the ratios far, where Eq. 5's bound acts.
overrides:
  ppo.learning_rate: 0.003
  ppo.update_epochs: 8
