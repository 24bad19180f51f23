extends: pbdb.yaml
name: song2023_pbdb_scratch
description: "clip2-PPO, PB-n + DB-n, from scratch (no behaviour cloning): the cloning ablation"
overrides:
  pretrain: null
  self_play.initial: [scratch]
