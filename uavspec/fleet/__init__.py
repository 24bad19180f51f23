"""A planar two-sided air-sea fleet game (Song et al. 2023): ships and fighters by macro-actions.

:mod:`~uavspec.fleet.types` is the shared vocabulary (unit order, commands, state,
observation); :mod:`~uavspec.fleet.config` every rule as data.
"""
