# The fleet game's small default (Song et al. 2023's air-sea wargame, scaled down): one carrier,
# two destroyers and 8 fighters a side. Every value not given keeps uavspec.fleet.config's
# default; the ones below are stated so the file reads as the game.
half_width: 120000.0        # map [-w, w]^2 [m]
decision_interval: 20.0     # [s] between two commands of a side
substeps: 4
time_limit: 2400.0          # [s]: 120 decision steps
max_missiles: 48
side:
  carriers: 1
  destroyers: 2
  fighters:
    air_to_air: 4
    air_defence: 2
    air_to_surface: 2
