# The paper's force (Song et al. 2023, Table 2 counts 16 fighters a side): one carrier, two
# destroyers and 16 fighters (8 air-to-air, 4 air-defence, 4 air-to-surface). Other rules are
# uavspec.fleet.config's defaults; more missile slots for the larger air battle.
half_width: 120000.0
decision_interval: 20.0
substeps: 4
time_limit: 2400.0
max_missiles: 96
side:
  carriers: 1
  destroyers: 2
  fighters:
    air_to_air: 8
    air_defence: 4
    air_to_surface: 4
