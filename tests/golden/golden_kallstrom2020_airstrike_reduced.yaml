# uavspec golden results: regenerate with `uavspec golden RUN --out FILE`.
format: 1
generator: uavspec 0.1.0 (uavspec golden)
spec:
  name: kallstrom2020-airstrike-reduced
  hash: 4c160a162361d4efb691dc2fe9ec1b7580ead7139df3a08f7d076528e7a8832f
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
          selected_objective: -68.99174087937197
          trials:
            '0':
              state: COMPLETE
              seed: 821328063
              objective: -68.99174087937197
      evaluation:
        episodes: 4
        successes: 0
        success_rate: 0.0
        success_interval:
        - 0.0
        - 0.4898908403969213
        outcomes:
          time_up: 4
        mean_return: -64.15560543342693
        mean_length: 60.0
        wins:
          blue:
            count: 0
            rate: 0.0
            interval:
            - 0.0
            - 0.4898908403969213
        ties:
          count: 4
          rate: 1.0
          interval:
          - 0.5101091596030786
          - 1.0
        returns_by_role:
          strike: -64.15560543342693
          escort: -64.15560543342693
        objectives_by_agent:
          strike:
            safe:
              mean: -54.554078793222914
              std: 1.9200420416748465
            tgt:
              mean: -8.512342398848588
              std: 3.9137287514962638
            time:
              mean: -60.0
              std: 0.0
          escort:
            safe:
              mean: -54.554078793222914
              std: 1.9200420416748465
            tgt:
              mean: -8.512342398848588
              std: 3.9137287514962638
            time:
              mean: -60.0
              std: 0.0
      scenarios:
        theta02:
          evaluation:
            episodes: 4
            successes: 0
            success_rate: 0.0
            success_interval:
            - 0.0
            - 0.4898908403969213
            outcomes:
              time_up: 4
            mean_return: -64.15560543342693
            mean_length: 60.0
            wins:
              blue:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.4898908403969213
            ties:
              count: 4
              rate: 1.0
              interval:
              - 0.5101091596030786
              - 1.0
            returns_by_role:
              strike: -64.15560543342693
              escort: -64.15560543342693
            objectives_by_agent:
              strike:
                safe:
                  mean: -54.554078793222914
                  std: 1.9200420416748465
                tgt:
                  mean: -8.512342398848588
                  std: 3.9137287514962638
                time:
                  mean: -60.0
                  std: 0.0
              escort:
                safe:
                  mean: -54.554078793222914
                  std: 1.9200420416748465
                tgt:
                  mean: -8.512342398848588
                  std: 3.9137287514962638
                time:
                  mean: -60.0
                  std: 0.0
            interval_method: wilson
        theta05:
          evaluation:
            episodes: 4
            successes: 0
            success_rate: 0.0
            success_interval:
            - 0.0
            - 0.4898908403969213
            outcomes:
              time_up: 4
            mean_return: -66.22875575879864
            mean_length: 60.0
            wins:
              blue:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.4898908403969213
            ties:
              count: 4
              rate: 1.0
              interval:
              - 0.5101091596030786
              - 1.0
            returns_by_role:
              strike: -66.22875575879864
              escort: -66.22875575879864
            objectives_by_agent:
              strike:
                safe:
                  mean: -54.95333600479996
                  std: 3.475714841022798
                tgt:
                  mean: -8.752087756398675
                  std: 3.597278452851988
                time:
                  mean: -60.0
                  std: 0.0
              escort:
                safe:
                  mean: -54.95333600479996
                  std: 3.475714841022798
                tgt:
                  mean: -8.752087756398675
                  std: 3.597278452851988
                time:
                  mean: -60.0
                  std: 0.0
            interval_method: wilson
        theta08:
          evaluation:
            episodes: 4
            successes: 0
            success_rate: 0.0
            success_interval:
            - 0.0
            - 0.4898908403969213
            outcomes:
              time_up: 4
            mean_return: -68.23415030471898
            mean_length: 60.0
            wins:
              blue:
                count: 0
                rate: 0.0
                interval:
                - 0.0
                - 0.4898908403969213
            ties:
              count: 4
              rate: 1.0
              interval:
              - 0.5101091596030786
              - 1.0
            returns_by_role:
              strike: -68.23415030471898
              escort: -68.23415030471898
            objectives_by_agent:
              strike:
                safe:
                  mean: -55.481446309421855
                  std: 5.050371164026573
                tgt:
                  mean: -9.137861042834619
                  std: 3.262707188800269
                time:
                  mean: -60.0
                  std: 0.0
              escort:
                safe:
                  mean: -55.481446309421855
                  std: 5.050371164026573
                tgt:
                  mean: -9.137861042834619
                  std: 3.262707188800269
                time:
                  mean: -60.0
                  std: 0.0
            interval_method: wilson
    ddpg:
      stages:
        main:
          selected_slot: 0
          selected_objective: -29.82055422598018
          trials:
            '0':
              state: COMPLETE
              seed: 821328063
              objective: -29.82055422598018
      evaluation:
        episodes: 4
        successes: 4
        success_rate: 1.0
        success_interval:
        - 0.5101091596030786
        - 1.0
        outcomes:
          reached: 4
        mean_return: -31.089107098928285
        mean_length: 33.25
        wins:
          blue:
            count: 4
            rate: 1.0
            interval:
            - 0.5101091596030786
            - 1.0
        ties:
          count: 0
          rate: 0.0
          interval:
          - 0.0
          - 0.4898908403969213
        returns_by_role:
          strike: -31.089107098928285
          escort: -31.089107098928285
        objectives_by_agent:
          strike:
            safe:
              mean: -45.58946369010907
              std: 7.817345015430112
            tgt:
              mean: 12.032463853158974
              std: 1.2334348127821002
            time:
              mean: -33.25
              std: 2.5860201081971503
          escort:
            safe:
              mean: -45.58946369010907
              std: 7.817345015430112
            tgt:
              mean: 12.032463853158974
              std: 1.2334348127821002
            time:
              mean: -33.25
              std: 2.5860201081971503
      scenarios:
        theta02:
          evaluation:
            episodes: 4
            successes: 4
            success_rate: 1.0
            success_interval:
            - 0.5101091596030786
            - 1.0
            outcomes:
              reached: 4
            mean_return: -31.089107098928285
            mean_length: 33.25
            wins:
              blue:
                count: 4
                rate: 1.0
                interval:
                - 0.5101091596030786
                - 1.0
            ties:
              count: 0
              rate: 0.0
              interval:
              - 0.0
              - 0.4898908403969213
            returns_by_role:
              strike: -31.089107098928285
              escort: -31.089107098928285
            objectives_by_agent:
              strike:
                safe:
                  mean: -45.58946369010907
                  std: 7.817345015430112
                tgt:
                  mean: 12.032463853158974
                  std: 1.2334348127821002
                time:
                  mean: -33.25
                  std: 2.5860201081971503
              escort:
                safe:
                  mean: -45.58946369010907
                  std: 7.817345015430112
                tgt:
                  mean: 12.032463853158974
                  std: 1.2334348127821002
                time:
                  mean: -33.25
                  std: 2.5860201081971503
            interval_method: wilson
        theta05:
          evaluation:
            episodes: 4
            successes: 4
            success_rate: 1.0
            success_interval:
            - 0.5101091596030786
            - 1.0
            outcomes:
              reached: 4
            mean_return: -27.366366109563764
            mean_length: 33.25
            wins:
              blue:
                count: 4
                rate: 1.0
                interval:
                - 0.5101091596030786
                - 1.0
            ties:
              count: 0
              rate: 0.0
              interval:
              - 0.0
              - 0.4898908403969213
            returns_by_role:
              strike: -27.366366109563764
              escort: -27.366366109563764
            objectives_by_agent:
              strike:
                safe:
                  mean: -45.55961291721192
                  std: 7.768138462702393
                tgt:
                  mean: 12.038440349042196
                  std: 1.2347877803652203
                time:
                  mean: -33.25
                  std: 2.5860201081971503
              escort:
                safe:
                  mean: -45.55961291721192
                  std: 7.768138462702393
                tgt:
                  mean: 12.038440349042196
                  std: 1.2347877803652203
                time:
                  mean: -33.25
                  std: 2.5860201081971503
            interval_method: wilson
        theta08:
          evaluation:
            episodes: 4
            successes: 4
            success_rate: 1.0
            success_interval:
            - 0.5101091596030786
            - 1.0
            outcomes:
              reached: 4
            mean_return: -23.665827252129674
            mean_length: 33.25
            wins:
              blue:
                count: 4
                rate: 1.0
                interval:
                - 0.5101091596030786
                - 1.0
            ties:
              count: 0
              rate: 0.0
              interval:
              - 0.0
              - 0.4898908403969213
            returns_by_role:
              strike: -23.665827252129674
              escort: -23.665827252129674
            objectives_by_agent:
              strike:
                safe:
                  mean: -45.54970760036955
                  std: 7.741582661618058
                tgt:
                  mean: 12.044114267944238
                  std: 1.2366126126776538
                time:
                  mean: -33.25
                  std: 2.5860201081971503
              escort:
                safe:
                  mean: -45.54970760036955
                  std: 7.741582661618058
                tgt:
                  mean: 12.044114267944238
                  std: 1.2366126126776538
                time:
                  mean: -33.25
                  std: 2.5860201081971503
            interval_method: wilson
