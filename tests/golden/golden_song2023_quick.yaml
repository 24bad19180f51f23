# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: song2023_pbdb
  hash: 92f83a035d9fabed
  seed: 0
tolerance:
  rtol: 1.0e-09
  atol: 1.0e-09
  note: The same spec, seed and platform give identical numbers, so the default tolerance
    is exact up to float printing; another platform (CPU, BLAS, torch build) may need
    a looser one.
numbers:
  fleet:
    rounds: 4
    samples: 1920
    archive:
    - pretrained
    - round_0003
    pretrain:
      samples: 420
      dropped: 0
      train:
        loss: 3.25569748878479
        nll/type: 2.4362199306488037
        accuracy/type: 0.05714285746216774
        nll/unit: 1.757610559463501
        accuracy/unit: 0.09615384787321091
        nll/target: 1.346023678779602
        accuracy/target: 0.38461539149284363
        accuracy/joint: 0.0071428571827709675
      held_out:
        loss: 3.12849760055542
        nll/type: 2.419071912765503
        accuracy/type: 0.5166666507720947
        nll/unit: 1.737109899520874
        accuracy/unit: 0.7250000238418579
        nll/target: 1.2035906314849854
        accuracy/target: 0.5384615659713745
        accuracy/joint: 0.4416666626930237
      versus_teacher:
        fighters_lost: 5.166666666666667
        ships_lost: 0.0
        units_destroyed: 1.0
        ships_destroyed: 0.0
        score: -416.6666666666667
        win: 0.0
    by_round:
      win_rate:
      - 0.25
      - 0.0
      - 0.625
      - 0.375
      diversity:
      - 0.0
      - 0.0
      - 0.0
      - 0.0
      policy_loss:
      - -0.0025111597843837097
      - -0.0009529170142279497
      - -0.0018029965502135425
      - -0.0010813951698460667
      policy_loss_var:
      - 8.07491299195162e-06
      - 1.3503298502297228e-06
      - 2.522762872526032e-06
      - 2.252246415639236e-06
      dual_clip_fraction:
      - 0.0
      - 0.0
      - 0.0
      - 0.0
      return:
      - -0.25910559105360126
      - -0.42336091996953146
      - -0.1267379169730013
      - -0.08427266274433383
    test:
      fighters_lost: 2.88
      ships_lost: 0.14
      units_destroyed: 1.2
      ships_destroyed: 0.02
      score: -218.0
      win: 0.24
    test_games: 50
    versus_rules:
      air_to_air_cooperative:
        fighters_lost: 4.8
        ships_lost: 0.0
        units_destroyed: 1.2
        ships_destroyed: 0.2
        score: -300.0
        win: 0.2
      joint_air_defence:
        fighters_lost: 0.8
        ships_lost: 0.0
        units_destroyed: 0.6
        ships_destroyed: 0.2
        score: 40.0
        win: 0.5
