extends: pbdb.yaml
name: song2023_pbdb_clip
description: "clip-PPO (no dual clip), PB-n + DB-n pool: the clip vs clip2 comparison"
overrides:
  ppo.dual_clip: null
