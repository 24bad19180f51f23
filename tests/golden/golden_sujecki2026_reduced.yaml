# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: sujecki2026-reduced
  hash: 2ed5167eccb895d7487e0f5c39a9fc5a340b25673607a216beaede48dd7cad54
  seed: 2026
tolerance:
  rtol: 1.0e-09
  atol: 1.0e-09
  note: The same spec, seed and platform give identical numbers, so the default tolerance
    is exact up to float printing; another platform (CPU, BLAS, torch build) may need
    a looser one.
numbers:
  algorithms:
    ppo:
      stages:
        open_field:
          selected_slot: 0
          selected_objective: 0.1
          trials:
            '0':
              state: COMPLETE
              seed: 580060174
              objective: 0.1
            '1':
              state: COMPLETE
              seed: 108373516
              objective: 0.0
        vertical:
          selected_slot: 0
          selected_objective: 0.0
          trials:
            '0':
              state: COMPLETE
              seed: 203843976
              objective: 0.0
            '1':
              state: COMPLETE
              seed: 1294286228
              objective: 0.0
        trees:
          selected_slot: 0
          selected_objective: 0.0
          trials:
            '0':
              state: COMPLETE
              seed: 2143615829
              objective: 0.0
      evaluation:
        episodes: 20
        successes: 0
        success_rate: 0.0
        success_interval:
        - 0.0
        - 0.16112516018512965
        outcomes:
          success: 0
          crash_ground: 0
          crash_obstacle: 7
          out_of_bounds: 0
          timeout: 13
        mean_return: -5.745366535030319
        mean_length: 218.25
        mean_time_to_target_s: null
        mean_path_length_m: 27.901764967356748
        mean_action_change: 0.00014334178640338816
      seed_repeats:
        seeds:
        - 1
        - 2
        success_rates:
        - 0.0
        - 0.0
        mean: 0.0
        interval:
        - 0.0
        - 0.0
    reinforce:
      stages:
        open_field:
          selected_slot: 0
          selected_objective: 0.0
          trials:
            '0':
              state: COMPLETE
              seed: 580060174
              objective: 0.0
            '1':
              state: COMPLETE
              seed: 108373516
              objective: 0.0
        vertical:
          selected_slot: 1
          selected_objective: 0.0
          trials:
            '0':
              state: COMPLETE
              seed: 203843976
              objective: 0.0
            '1':
              state: COMPLETE
              seed: 1294286228
              objective: 0.0
        trees:
          selected_slot: 0
          selected_objective: 0.0
          trials:
            '0':
              state: COMPLETE
              seed: 2143615829
              objective: 0.0
      evaluation:
        episodes: 20
        successes: 0
        success_rate: 0.0
        success_interval:
        - 0.0
        - 0.16112516018512965
        outcomes:
          success: 0
          crash_ground: 0
          crash_obstacle: 0
          out_of_bounds: 0
          timeout: 20
        mean_return: -3.4898112282262788
        mean_length: 250.0
        mean_time_to_target_s: null
        mean_path_length_m: 8.893566562523322
        mean_action_change: 9.931809164138627e-06
      seed_repeats:
        seeds:
        - 1
        - 2
        success_rates:
        - 0.0
        - 0.0
        mean: 0.0
        interval:
        - 0.0
        - 0.0
