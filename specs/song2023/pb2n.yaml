extends: pbdb.yaml
name: song2023_pb2n
description: "clip2-PPO, PB-2n: the 4 best-performing archived models only"
overrides:
  self_play.opponents: performance
