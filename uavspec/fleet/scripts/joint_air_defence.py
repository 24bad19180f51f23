"""Song et al.'s joint air-defence rule algorithm (0 % in their Table 2) as a point of the rule
family: every fighter stays over the own ships (returns to the carrier) and attacks only enemy
fighters within the defence radius around the fleet, nothing strikes ships, and the ships turn
away from the nearest detected enemy at top speed."""

from __future__ import annotations

from uavspec.fleet.scripts.registry import SCRIPTS
from uavspec.fleet.scripts.rule_family import RuleParams, RuleScript

JOINT_AIR_DEFENCE = RuleParams(
    engage_radius=30_000.0,
    pair_size=1,
    air_to_air_fleet_radius=30_000.0,
    defence_radius=30_000.0,
    defence_pair_size=1,
    strike_ships=False,
    avoid_on_missile=True,
    avoid_within=20.0,
    return_when_empty=True,
    air_to_air_station="carrier",
    air_defence_station="carrier",
    air_to_surface_station="carrier",
    command_priority="threat",
    ship_policy="retreat",
)


@SCRIPTS.register("joint_air_defence")
def joint_air_defence(*, seed: int = 0) -> RuleScript:
    """The family at :data:`JOINT_AIR_DEFENCE`."""
    return RuleScript(JOINT_AIR_DEFENCE, seed=seed)
