extends: pbdb.yaml
name: song2023_scripted
description: "baseline: the two rule algorithms only, no self-play"
overrides:
  self_play.opponents: scripted
  self_play.scripts: [air_to_air_cooperative, joint_air_defence]
