extends: pbdb.yaml
name: song2023_uniform
description: "baseline: opponents uniform over the whole archive"
overrides:
  self_play.opponents: uniform
