"""Song et al.'s air-to-air cooperative rule algorithm (79 % in their Table 2) as a point of
the rule family: air-to-air fighters sweep toward the enemy and attack detected enemy fighters
in pairs, air-defence fighters stay over the own ships and attack fighters that come within
the defence radius, air-to-surface fighters strike a detected carrier (else the nearest ship)
when no enemy fighter is near them, every fighter avoids an incoming missile, and the ships
hold station (stop) behind the fighters."""

from __future__ import annotations

from uavspec.fleet.scripts.registry import SCRIPTS
from uavspec.fleet.scripts.rule_family import RuleParams, RuleScript

AIR_TO_AIR_COOPERATIVE = RuleParams(
    engage_radius=60_000.0,
    pair_size=2,
    defence_radius=30_000.0,
    defence_pair_size=1,
    strike_ships=True,
    strike_when_clear_radius=20_000.0,
    strike_target="carrier",
    avoid_on_missile=True,
    avoid_within=20.0,
    return_when_empty=True,
    air_to_air_station="sweep",
    air_defence_station="carrier",
    air_to_surface_station="patrol",
    sweep_depth=30_000.0,
    command_priority="threat",
    ship_policy="hold",
    ship_speed_fraction=0.0,
)


@SCRIPTS.register("air_to_air_cooperative")
def air_to_air_cooperative(*, seed: int = 0) -> RuleScript:
    """The family at :data:`AIR_TO_AIR_COOPERATIVE`."""
    return RuleScript(AIR_TO_AIR_COOPERATIVE, seed=seed)
