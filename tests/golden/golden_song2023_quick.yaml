# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: song2023_pbdb
  hash: f015642858d4bd7c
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
      policy_loss_var:
      - 8.07491299195162e-06
      - 1.3503298502297228e-06
      - 2.522762872526032e-06
      - 2.252246415639236e-06
    test:
      fighters_lost: 2.88
      ships_lost: 0.14
      units_destroyed: 1.2
      ships_destroyed: 0.02
      score: -218.0
      win: 0.24
    test_games: 50
