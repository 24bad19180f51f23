# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: sujecki2026-reduced
  hash: c9094bda2487c89c5dbbc59da53f44dec89d0aceb9f8cb31c765a3a075f8cbc4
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
          crash_obstacle: 9
          out_of_bounds: 0
          timeout: 11
        mean_return: -15.082404336760803
        mean_length: 206.55
        mean_time_to_target_s: null
        mean_path_length_m: 26.385314589351232
        mean_action_change: 0.00017995762663404049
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
        mean_return: -3.093226520807556
        mean_length: 250.0
        mean_time_to_target_s: null
        mean_path_length_m: 9.961302856779355
        mean_action_change: 1.0926595053713584e-05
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
