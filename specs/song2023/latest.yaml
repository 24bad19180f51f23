extends: pbdb.yaml
name: song2023_latest
description: "baseline: the newest archived model only"
overrides:
  self_play.opponents: latest
