# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: chen2024-reduced
  hash: 5abdc9709b7e4bcdf7fef640f7808c6cbd7c542cb3f45096280a726ddde581a7
  seed: 0
tolerance:
  rtol: 1.0e-09
  atol: 1.0e-09
  note: The same spec, seed and platform give identical numbers, so the default tolerance
    is exact up to float printing; another platform (CPU, BLAS, torch build) may need
    a looser one.
numbers:
  algorithms:
    sac_vs_sac:
      stages:
        main:
          selected_slot: 0
          selected_objective: 0.0
          trials:
            '0':
              state: COMPLETE
              seed: 821328063
              objective: 0.0
      evaluation:
        episodes: 20
        successes: 20
        success_rate: 1.0
        success_interval:
        - 0.8388748398148705
        - 1.0
        outcomes:
          attacker_landed: 20
        mean_return: -127.17581246419931
        mean_length: 30.4
        wins:
          attackers:
            count: 0
            rate: 0.0
            interval:
            - 0.0
            - 0.16112516018512965
          defenders:
            count: 20
            rate: 1.0
            interval:
            - 0.8388748398148705
            - 1.0
        ties:
          count: 0
          rate: 0.0
          interval:
          - 0.0
          - 0.16112516018512965
        returns_by_role:
          defender: -127.17581246419931
          attacker: 113.45242518764299
      scenarios:
        paper_start:
          evaluation:
            episodes: 20
            successes: 20
            success_rate: 1.0
            success_interval:
            - 0.8388748398148705
            - 1.0
            outcomes:
              attacker_landed: 20
            mean_return: -127.17581246419931
            mean_length: 30.4
            wins:
              attackers:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.16112516018512965
              defenders:
                count: 20
                rate: 1.0
                interval:
                - 0.8388748398148705
                - 1.0
            ties:
              count: 0
              rate: 0.0
              interval:
              - 0.0
              - 0.16112516018512965
            returns_by_role:
              defender: -127.17581246419931
              attacker: 113.45242518764299
            interval_method: wilson
        changed_start:
          evaluation:
            episodes: 20
            successes: 20
            success_rate: 1.0
            success_interval:
            - 0.8388748398148705
            - 1.0
            outcomes:
              attacker_landed: 20
            mean_return: -608.5500566565396
            mean_length: 29.95
            wins:
              attackers:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.16112516018512965
              defenders:
                count: 20
                rate: 1.0
                interval:
                - 0.8388748398148705
                - 1.0
            ties:
              count: 0
              rate: 0.0
              interval:
              - 0.0
              - 0.16112516018512965
            returns_by_role:
              defender: -608.5500566565396
              attacker: 426.7298978720146
            interval_method: wilson
