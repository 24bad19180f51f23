# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: golden_tiny
  hash: 1f89115254b1d8d7dbd7ce8cdd71c08fb2f5bf1137d88b2edbf134d2e933151a
  seed: 11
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
        near:
          selected_slot: 0
          selected_objective: 2.8977332646095246
          trials:
            '0':
              state: COMPLETE
              seed: 1926383459
              objective: 2.8977332646095246
            '1':
              state: COMPLETE
              seed: 1202793740
              objective: 2.3998377421579433
        far:
          selected_slot: 1
          selected_objective: 5.92365974647574
          trials:
            '0':
              state: COMPLETE
              seed: 592467769
              objective: 5.857611720354428
            '1':
              state: COMPLETE
              seed: 1988853803
              objective: 5.92365974647574
      evaluation:
        episodes: 10
        successes: 0
        success_rate: 0.0
        success_interval:
        - 0.0
        - 0.2775328030260577
        outcomes:
          success: 0
          crash_ground: 0
          crash_obstacle: 0
          out_of_bounds: 0
          timeout: 10
        mean_return: 6.233438747468602
        mean_length: 40.0
        mean_time_to_target_s: null
        mean_path_length_m: 4.236153652095345
        mean_action_change: 0.008150710262254748
