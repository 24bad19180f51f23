# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: kallstrom2020-recon-reduced
  hash: e3241bfc04d6efefdaf98194e7bf236d8c2cf94ab601134ee58f6c07dbbb1aff
  seed: 0
tolerance:
  rtol: 1.0e-09
  atol: 1.0e-09
  note: The same spec, seed and platform give identical numbers, so the default tolerance
    is exact up to float printing; another platform (CPU, BLAS, torch build) may need
    a looser one.
numbers:
  algorithms:
    maddpg:
      stages:
        main:
          selected_slot: 0
          selected_objective: -60.0
          trials:
            '0':
              state: COMPLETE
              seed: 821328063
              objective: -60.0
      evaluation:
        episodes: 10
        successes: 0
        success_rate: 0.0
        success_interval:
        - 0.0
        - 0.2775328030260577
        outcomes:
          time_up: 10
        mean_return: -50.0
        mean_length: 60.0
        wins:
          blue:
            count: 0
            rate: 0.0
            interval:
            - 0.0
            - 0.2775328030260577
        ties:
          count: 10
          rate: 1.0
          interval:
          - 0.7224671969739421
          - 1.0
        returns_by_role:
          aircraft: -50.0
      scenarios:
        r5km:
          evaluation:
            episodes: 10
            successes: 0
            success_rate: 0.0
            success_interval:
            - 0.0
            - 0.2775328030260577
            outcomes:
              time_up: 10
            mean_return: -50.0
            mean_length: 60.0
            wins:
              blue:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.2775328030260577
            ties:
              count: 10
              rate: 1.0
              interval:
              - 0.7224671969739421
              - 1.0
            returns_by_role:
              aircraft: -50.0
            interval_method: wilson
        r10km:
          evaluation:
            episodes: 10
            successes: 0
            success_rate: 0.0
            success_interval:
            - 0.0
            - 0.2775328030260577
            outcomes:
              time_up: 10
            mean_return: -55.0
            mean_length: 60.0
            wins:
              blue:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.2775328030260577
            ties:
              count: 10
              rate: 1.0
              interval:
              - 0.7224671969739421
              - 1.0
            returns_by_role:
              aircraft: -55.0
            interval_method: wilson
        r20km:
          evaluation:
            episodes: 10
            successes: 0
            success_rate: 0.0
            success_interval:
            - 0.0
            - 0.2775328030260577
            outcomes:
              time_up: 10
            mean_return: -55.0
            mean_length: 60.0
            wins:
              blue:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.2775328030260577
            ties:
              count: 10
              rate: 1.0
              interval:
              - 0.7224671969739421
              - 1.0
            returns_by_role:
              aircraft: -55.0
            interval_method: wilson
