extends: pbdb.yaml
name: song2023_window
description: "baseline (ML-Agents): the learner itself half the time, else uniform over the last 10 archived"
overrides:
  self_play.opponents: window
  self_play.window: 10
  self_play.play_latest_ratio: 0.5
