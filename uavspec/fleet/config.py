"""The fleet game's rules as data: every constant of the map, the units, the weapons and the
score is a field here, so a spec states the whole game (Song et al. 2023 do not give them: they
are a competition's rules; the defaults are ours, documented field by field).

>>> game = FleetGame()                          # the small default: 1 carrier, 2 destroyers,
>>> game.side.units                             # 8 fighters a side -> 11
"""

from __future__ import annotations

from pydantic import Field, model_validator

from uavspec.spec.base import StrictModel

Metres = float
Seconds = float


class Fighters(StrictModel):
    """Fighters of one side by role."""

    air_to_air: int = Field(4, ge=0, le=64, description="Air-to-air fighters (AA missiles).")
    air_defence: int = Field(
        2, ge=0, le=64, description="Air-defence fighters: fewer AA missiles, stay near ships."
    )
    air_to_surface: int = Field(
        2, ge=0, le=64, description="Air-to-surface fighters (anti-ship missiles only)."
    )

    @property
    def count(self) -> int:
        return self.air_to_air + self.air_defence + self.air_to_surface


class SideForces(StrictModel):
    """One side's forces (both sides are identical)."""

    carriers: int = Field(
        1, ge=1, le=4, description="Aircraft carriers (sinking all of them ends the game)."
    )
    destroyers: int = Field(2, ge=0, le=16, description="Escort destroyers.")
    fighters: Fighters = Field(default_factory=Fighters)

    @property
    def units(self) -> int:
        """U_side: units of one side."""
        return self.carriers + self.destroyers + self.fighters.count


class Spawn(StrictModel):
    """Where a side starts: uniform in a box around its base, headings ~ N(toward the enemy, σ).

    Red's base is at (-base_distance, 0), blue's at (+base_distance, 0).
    """

    base_distance: Metres = Field(
        70_000.0, gt=0, le=1e6, description="Base x offset from the centre [m]."
    )
    ship_spread: tuple[Metres, Metres] = Field(
        (8_000.0, 15_000.0),
        description="Ships: uniform half-sizes (x, y) of the box around the base [m].",
    )
    fighter_spread: tuple[Metres, Metres] = Field(
        (15_000.0, 30_000.0), description="Fighters: uniform half-sizes (x, y) of the box [m]."
    )
    fighter_forward: Metres = Field(
        15_000.0,
        ge=0,
        le=1e6,
        description="Fighters' box centre ahead of the base toward the enemy [m].",
    )
    heading_std_deg: float = Field(
        20.0, ge=0, le=180, description="σ of the normal heading around 'toward the enemy' [deg]."
    )


class Patrol(StrictModel):
    """The side's octagonal patrol area (Fig. 6): a regular octagon ahead of its base."""

    forward: Metres = Field(
        35_000.0, ge=0, le=1e6, description="Centre ahead of the base toward the enemy [m]."
    )
    radius: Metres = Field(12_000.0, gt=0, le=1e6, description="Circumradius of the octagon [m].")


class FighterModel(StrictModel):
    """Fighter kinematics, sensing and stores (planar: constant altitude)."""

    speed_low: float = Field(180.0, gt=0, le=1000, description="Low patrol speed [m/s].")
    speed_max: float = Field(340.0, gt=0, le=1000, description="Top speed [m/s].")
    speed_step: float = Field(
        40.0, gt=0, le=1000, description="Speed change of accelerate/decelerate [m/s]."
    )
    turn_rate_deg: float = Field(6.0, gt=0, le=90, description="Turn rate [deg/s].")
    detect_range: Metres = Field(
        60_000.0, gt=0, le=1e6, description="Radar range: enemy units seen [m]."
    )
    aa_missiles: tuple[int, int, int] = Field(
        (4, 2, 0),
        description="Air-to-air missiles by role (air_to_air, air_defence, air_to_surface).",
    )
    as_missiles: tuple[int, int, int] = Field(
        (0, 0, 2),
        description="Anti-ship missiles by role (air_to_air, air_defence, air_to_surface).",
    )
    decoys: int = Field(2, ge=0, le=100, description="Decoys per fighter (dropped by 'avoid').")
    fire_interval: Seconds = Field(
        20.0, gt=0, le=1e4, description="Seconds between two shots of one fighter."
    )


class ShipModel(StrictModel):
    """Ship kinematics, hit points and surface-to-air defence (the SAM zone around each ship has
    the radius of ``weapons.surface_to_air.range``)."""

    speed_max: float = Field(15.0, gt=0, le=100, description="Top speed [m/s].")
    speed_step: float = Field(
        5.0, gt=0, le=100, description="Speed change of ship_speed_up/down [m/s]."
    )
    heading_step_deg: float = Field(
        30.0, gt=0, le=180, description="Heading change of ship_turn_* [deg]."
    )
    turn_rate_deg: float = Field(
        1.0, gt=0, le=90, description="Turn rate toward the ordered heading [deg/s]."
    )
    carrier_hits: int = Field(4, ge=1, le=100, description="Anti-ship hits that sink a carrier.")
    destroyer_hits: int = Field(
        2, ge=1, le=100, description="Anti-ship hits that sink a destroyer."
    )
    detect_range: Metres = Field(80_000.0, gt=0, le=1e6, description="Ship radar range [m].")
    sam_missiles: tuple[int, int] = Field(
        (8, 16), description="SAM missiles of a (carrier, destroyer)."
    )
    sam_interval: Seconds = Field(
        15.0, gt=0, le=1e4, description="Seconds between two SAM shots of one ship."
    )


class MissileModel(StrictModel):
    """One missile type: flight, range and kill probability.

    ``p = p_max · (1 - (1 - p_at_max_range) · (d / range)²) · aspect · decoy`` with d the launch
    distance; ``aspect`` is 1 for a shot at the target's tail and ``head_on_factor`` head-on
    (linear in the angle between the target's heading and the line of sight); a target that is
    avoiding with a decoy out multiplies p by ``decoy_factor`` (at impact).
    """

    range: Metres = Field(gt=0, le=1e6, description="Maximum launch distance [m].")
    speed: float = Field(
        gt=0, le=1e4, description="Mean flight speed [m/s] (time of flight = d / speed)."
    )
    p_max: float = Field(ge=0, le=1, description="Kill probability at zero range, tail aspect.")
    p_at_max_range: float = Field(
        ge=0, le=1, description="Fraction of p_max left at maximum range."
    )
    head_on_factor: float = Field(1.0, ge=0, le=1, description="Aspect factor of a head-on shot.")
    decoy_factor: float = Field(
        1.0, ge=0, le=1, description="Factor on p for a target avoiding with a decoy."
    )


def _aa() -> MissileModel:
    return MissileModel(
        range=40_000.0,
        speed=1000.0,
        p_max=0.8,
        p_at_max_range=0.4,
        head_on_factor=0.7,
        decoy_factor=0.4,
    )


def _as() -> MissileModel:
    return MissileModel(
        range=60_000.0,
        speed=300.0,
        p_max=0.7,
        p_at_max_range=0.6,
        head_on_factor=1.0,
        decoy_factor=1.0,
    )


def _sam() -> MissileModel:
    return MissileModel(
        range=25_000.0,
        speed=1000.0,
        p_max=0.6,
        p_at_max_range=0.3,
        head_on_factor=0.8,
        decoy_factor=0.5,
    )


class Weapons(StrictModel):
    air_to_air: MissileModel = Field(default_factory=_aa, description="Fighter vs fighter.")
    anti_ship: MissileModel = Field(
        default_factory=_as, description="Fighter vs ship (air-to-surface fighters)."
    )
    surface_to_air: MissileModel = Field(
        default_factory=_sam,
        description="Ship vs fighter: its range is the radius of each ship's SAM zone.",
    )


class Score(StrictModel):
    """Points for each enemy unit destroyed; a side loses ``loss_factor`` times as many for each
    of its own lost. The score decides the game at the time limit."""

    fighter: float = Field(100.0, ge=0, le=1e6, description="Points for a fighter.")
    destroyer: float = Field(400.0, ge=0, le=1e6, description="Points for a destroyer.")
    carrier: float = Field(1500.0, ge=0, le=1e6, description="Points for a carrier.")
    loss_factor: float = Field(
        1.0, ge=0, le=100, description="Own losses cost this times the points."
    )


class RewardModel(StrictModel):
    """The learner's reward per decision step: the change of its score minus the enemy's,
    times ``score_scale``, plus ``win`` / ``loss`` / ``draw`` at the end (zero-sum)."""

    score_scale: float = Field(
        1e-3, ge=0, le=1e3, description="Reward per point of score difference."
    )
    win: float = Field(1.0, ge=-1e3, le=1e3, description="Reward for a win.")
    loss: float = Field(-1.0, ge=-1e3, le=1e3, description="Reward for a loss.")
    draw: float = Field(0.0, ge=-1e3, le=1e3, description="Reward for a draw.")


class FleetGame(StrictModel):
    """A planar two-sided air-sea game (Song et al. 2023), every rule as data."""

    half_width: Metres = Field(
        120_000.0,
        gt=0,
        le=1e6,
        description="The map is [-w, w]² [m]; units leaving it are clamped to it.",
    )
    decision_interval: Seconds = Field(
        20.0, gt=0, le=3600, description="Seconds between two commands of a side."
    )
    substeps: int = Field(4, ge=1, le=100, description="Integration steps per decision step.")
    time_limit: Seconds = Field(
        2400.0, gt=0, le=1e6, description="Game length [s]; then the higher score wins."
    )
    max_missiles: int = Field(
        48, ge=1, le=4096, description="Missile slots per game (launches beyond them wait)."
    )
    side: SideForces = Field(default_factory=SideForces)
    spawn: Spawn = Field(default_factory=Spawn)
    patrol: Patrol = Field(default_factory=Patrol)
    fighter: FighterModel = Field(default_factory=FighterModel)
    ship: ShipModel = Field(default_factory=ShipModel)
    weapons: Weapons = Field(default_factory=Weapons)
    score: Score = Field(default_factory=Score)
    reward: RewardModel = Field(default_factory=RewardModel)

    @model_validator(mode="after")
    def _speeds_ordered(self) -> FleetGame:
        if self.fighter.speed_low > self.fighter.speed_max:
            raise ValueError(
                "fighter.speed_low must be <= fighter.speed_max, but got "
                f"speed_low={self.fighter.speed_low} and speed_max={self.fighter.speed_max}"
            )
        return self

    @property
    def decision_steps(self) -> int:
        """Decision steps per game (the time limit rounded up)."""
        return -(-round(self.time_limit * 1e6) // round(self.decision_interval * 1e6))
