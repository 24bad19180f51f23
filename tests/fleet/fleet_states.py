"""Hand-made fleet states for the tests: one game, the units placed where a test wants them."""

from __future__ import annotations

import numpy as np

from uavspec.fleet.config import FleetGame, MissileModel, Weapons
from uavspec.fleet.sim import initial
from uavspec.fleet.types import FleetState

U_SIDE = FleetGame().side.units  # 11: carrier 0, destroyers 1-2, AA 3-6, AD 7-8, AS 9-10
RED_AA, RED_AS, BLUE = 3, 9, U_SIDE


def sure_game(**changes: object) -> FleetGame:
    """The default game with missiles that always hit (p = 1 at any range and aspect)."""
    sure = {"p_max": 1.0, "p_at_max_range": 1.0, "head_on_factor": 1.0, "decoy_factor": 1.0}
    w = FleetGame().weapons
    weapons = Weapons(
        air_to_air=MissileModel(**{**w.air_to_air.model_dump(), **sure}),
        anti_ship=MissileModel(**{**w.anti_ship.model_dump(), **sure}),
        surface_to_air=MissileModel(**{**w.surface_to_air.model_dump(), **sure}),
    )
    return FleetGame.model_validate({"weapons": weapons, **changes})


def still(game: FleetGame, place: dict[int, tuple[float, float, float]]) -> FleetState:
    """One game with only the carriers (far apart, still) and the units ``place`` names
    (unit -> x, y [m], heading [deg]) alive, every unit at speed 0."""
    s = initial(game, 1, np.random.default_rng(0))
    u_side = game.side.units
    s.alive[:] = False
    s.speed[:] = 0.0
    for u, side_x, h in ((0, -100_000.0, 0.0), (u_side, 100_000.0, np.pi)):
        s.alive[0, u], s.x[0, u], s.y[0, u] = True, side_x, 0.0
        s.heading[0, u] = s.order_heading[0, u] = h
    for u, (x, y, h) in place.items():
        s.alive[0, u], s.x[0, u], s.y[0, u] = True, x, y
        s.heading[0, u] = s.order_heading[0, u] = np.deg2rad(h)
    return s


def none(n: int = 1) -> np.ndarray:
    return np.zeros((n, 3), np.int64)


def cmd(typ: int, unit: int, target: int = 0) -> np.ndarray:
    return np.array([[typ, unit, target]], np.int64)
