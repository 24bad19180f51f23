extends: pbdb.yaml
name: song2023_db2n
description: "clip2-PPO, DB-2n: the 4 most diverse archived models only"
overrides:
  self_play.opponents: diversity
