# Song et al. (2023): self-play in a two-sided air-sea game. The shared part of every variant:
# the game (the small default force: 1 carrier, 2 destroyers, 8 fighters a side), behaviour
# cloning from the air-to-air cooperative rule, clip2-PPO over the entity-attention policy,
# the PB-n + DB-n pool and the test against a 50-variant panel of rule algorithms.
# This is the main variant; every other file here extends it and changes one thing.
name: song2023_pbdb
seed: 0
description: "clip2-PPO, PB-n + DB-n pool (n = 2), initialised by behaviour cloning"
game:
  # The default game at a coarser clock (a command every 30 s, 30 min games: 60 decisions),
  # so that 27 runs fit the study's 30-minute budget on 2 cores.
  decision_interval: 30
  time_limit: 1800
pretrain:
  teacher: air_to_air_cooperative
  opponents: [air_to_air_cooperative, joint_air_defence]
  games: 96
  epochs: 15
  test_games: 64
ppo:
  rounds: 40
  games: 32
  learning_rate: 0.0003
  update_epochs: 2
  num_minibatches: 4
  dual_clip: 3.0
  ent_coef: 0.01
  net:
    embed_dim: 32
    attention_heads: 4
    encoder_layers: 1
    feedforward: 64
    head_hidden: [64]
    value_hidden: [64, 64]
self_play:
  opponents: pb_db
  pool: {pb: 2, db: 2}
  initial: [pretrained]
  archive_when: beats_pool_or_more_diverse
  beat_win_rate: 0.55
  evaluation_games: 8
evaluation:
  panel: 50
  panel_seed: 2023
  games: 334           # x 3 seeds: 1002 panel games per Table 2 row
  rules: [air_to_air_cooperative, joint_air_defence]
  rule_games: 50       # the final policy against each rule alone
  curve_every: 5       # a learning-curve point against the two rules every 5 rounds
  curve_games: 16
