extends: pbdb_hot.yaml
name: song2023_pbdb_clip_hot
description: "clip-PPO (no dual clip), PB-n + DB-n, large updates: clip vs clip2 where the bound binds"
overrides:
  ppo.dual_clip: null
