"""The rule family: one parameterised rule script, and the seeded panel of its variants.

:class:`RuleParams` states a rule algorithm as data (how fighters of each role engage, strike,
avoid and wait, how ships move, which unit is commanded first); :class:`RuleScript` plays it.
The side gives one command a decision step, so each step the script works out what every unit
should be doing (:mod:`._rules`) and commands the one unit that most needs a change: the
highest priority (``threat``: avoid > defend the fleet > air-to-air attack > strike > return
when empty > station > ship manoeuvre) or the next unit in turn (``round_robin``).
:func:`panel` draws the evaluation panel of variants from seeded ranges.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from uavspec.fleet.config import FleetGame
from uavspec.fleet.scripts._rules import fighter_wants, ship_wants
from uavspec.fleet.scripts._view import side_view
from uavspec.fleet.scripts.base import FleetScript, no_commands, sanitise
from uavspec.fleet.scripts.registry import SCRIPTS
from uavspec.fleet.types import FIGHTER, Commands, FleetState
from uavspec.spec.base import StrictModel

Station = Literal["patrol", "carrier", "sweep"]
"""Where an idle fighter goes: its side's patrol area, its carrier (``return``), or a sweep
toward the enemy (fly on while facing it, short of ``sweep_depth``; patrol otherwise)."""

Radius = Annotated[float, Field(gt=0, le=1e6)]


class RuleParams(StrictModel):
    """One rule algorithm of the family; distances [m] in the world, ``sweep_depth`` along the
    side's own x axis (its base at ``-spawn.base_distance``, the centre at 0)."""

    engage_radius: Radius = Field(
        60_000.0, description="Air-to-air fighters attack detected enemy fighters this near [m]."
    )
    pair_size: int = Field(
        2, ge=1, le=3, description="Air-to-air fighters sent at one target (2: in pairs)."
    )
    air_to_air_fleet_radius: Radius | None = Field(
        None,
        description="If set, air-to-air fighters attack only enemies this near the own fleet [m].",
    )
    defence_radius: Radius = Field(
        30_000.0,
        description="Air-defence fighters attack enemy fighters this near an own ship [m].",
    )
    defence_pair_size: int = Field(
        1, ge=1, le=3, description="Air-defence fighters sent at one target."
    )
    strike_ships: bool = Field(
        True, description="Air-to-surface fighters attack detected enemy ships."
    )
    strike_when_clear_radius: float = Field(
        20_000.0,
        ge=0,
        le=1e6,
        description="...only while no detected enemy fighter is this near the striker [m].",
    )
    strike_target: Literal["nearest", "carrier"] = Field(
        "carrier", description="The ship struck: the nearest, or a carrier when one is seen."
    )
    avoid_on_missile: bool = Field(
        True, description="A fighter with a missile incoming avoids (steers away, decoy)."
    )
    avoid_within: float = Field(
        20.0, gt=0, le=600, description="...when the missile's time to impact is this short [s]."
    )
    return_when_empty: bool = Field(
        True, description="A fighter out of missiles returns to its carrier."
    )
    air_to_air_station: Station = Field("patrol", description="Idle air-to-air fighters.")
    air_defence_station: Station = Field("carrier", description="Idle air-defence fighters.")
    air_to_surface_station: Station = Field("patrol", description="Idle air-to-surface fighters.")
    sweep_depth: float = Field(
        30_000.0, ge=-1e6, le=1e6, description="A sweep turns back at this own-frame x [m]."
    )
    sweep_cone_deg: float = Field(
        30.0, gt=0, le=180, description="A sweep flies on while heading this near the enemy [deg]."
    )
    sweep_speed: Literal["low", "fast"] = Field(
        "low", description="Sweep at the low speed, or accelerate to top speed."
    )
    command_priority: Literal["threat", "round_robin"] = Field(
        "threat", description="Which unit the step's one command goes to."
    )
    ship_policy: Literal["hold", "retreat", "advance"] = Field(
        "hold",
        description="Ships keep their heading, turn away from the nearest seen enemy at top "
        "speed, or head for the enemy base.",
    )
    ship_speed_fraction: float = Field(
        0.0, ge=0, le=1, description="Ship speed of hold / advance, a fraction of top speed."
    )


class RuleScript(FleetScript):
    """Plays :class:`RuleParams`; its per-game memory is the round-robin pointer. The rules draw
    nothing at random: ``seed`` is kept for the interface."""

    def __init__(self, params: RuleParams | None = None, *, seed: int = 0) -> None:
        self.params = params if params is not None else RuleParams()
        self.seed = seed
        self._pointer: np.ndarray | None = None
        self._time: np.ndarray | None = None

    def reset(self, mask: np.ndarray) -> None:
        if self._pointer is None or self._time is None:
            return
        m = np.asarray(mask, dtype=bool)
        self._pointer[m] = 0
        self._time[m] = -np.inf

    def _memory(self, n: int, time: np.ndarray) -> np.ndarray:
        """The round-robin pointer (N,), allocated for the first N seen; a game whose clock went
        back restarted without :meth:`reset` and is reset."""
        if self._pointer is None or self._time is None:
            self._pointer = np.zeros(n, dtype=np.int64)
            self._time = np.full(n, -np.inf)
        if self._pointer.shape != (n,):
            raise ValueError(
                f"state must hold the {self._pointer.shape[0]} games this script started with, "
                f"but got N={n}"
            )
        self.reset(time < self._time)
        self._time[:] = time
        return self._pointer

    def act(self, state: FleetState, side: int, game: FleetGame) -> Commands:
        view = side_view(state, side, game)
        n, u = view.alive.shape
        pointer = self._memory(n, view.time)
        p = self.params
        fw, sw = fighter_wants(view, game, p), ship_wants(view, game, p)
        is_ship = (view.kind != FIGHTER)[None, :]
        typ = np.where(is_ship, sw.type, fw.type)
        target = np.where(is_ship, -1, fw.target)
        prio = np.where(is_ship, sw.priority, fw.priority)
        need = (fw.need | sw.need) & ~view.done[:, None]
        rows = np.arange(n)
        if p.command_priority == "threat":
            k = np.where(need, prio, -np.inf).argmax(axis=1)
        else:
            rank = (np.arange(u)[None, :] - pointer[:, None]) % u
            k = np.where(need, rank, u).argmin(axis=1)
        some = need[rows, k]
        pointer[some] = (k[some] + 1) % u
        cmd = no_commands(n)
        cmd[some, 0] = typ[rows, k][some]
        cmd[some, 1] = k[some]
        cmd[some, 2] = np.maximum(target[rows, k], 0)[some]
        return sanitise(cmd, state, side, game)


def _draw(rng: np.random.Generator) -> RuleParams:
    def km(lo: float, hi: float) -> float:
        return float(round(rng.uniform(lo, hi) / 1000.0) * 1000.0)

    stations: tuple[Station, ...] = ("patrol", "carrier", "sweep")
    return RuleParams(
        engage_radius=km(20_000, 60_000),
        pair_size=int(rng.integers(1, 4)),
        air_to_air_fleet_radius=km(20_000, 60_000) if rng.random() < 0.3 else None,
        defence_radius=km(15_000, 50_000),
        defence_pair_size=int(rng.integers(1, 3)),
        strike_ships=bool(rng.random() < 0.8),
        strike_when_clear_radius=km(0, 30_000),
        strike_target="carrier" if rng.random() < 0.5 else "nearest",
        avoid_on_missile=bool(rng.random() < 0.8),
        avoid_within=float(rng.integers(5, 31)),
        return_when_empty=bool(rng.random() < 0.5),
        air_to_air_station=stations[int(rng.integers(3))],
        air_defence_station=stations[int(rng.integers(2))],
        air_to_surface_station=stations[int(rng.integers(3))],
        sweep_depth=km(-20_000, 50_000),
        sweep_cone_deg=float(rng.integers(15, 46)),
        sweep_speed="low" if rng.random() < 0.5 else "fast",
        command_priority="threat" if rng.random() < 0.7 else "round_robin",
        ship_policy=("hold", "retreat", "advance")[int(rng.integers(3))],
        ship_speed_fraction=float(rng.integers(0, 11)) / 10.0,
    )


def panel(n: int = 50, *, seed: int = 0) -> list[tuple[str, RuleParams]]:
    """``n`` distinct variants ``(f"rule_{i:03d}", params)`` drawn from the family's ranges by
    ``np.random.default_rng(seed)`` (a repeat is drawn again): the evaluation panel as data."""
    if not 1 <= n <= 1000:
        raise ValueError(f"n must be in [1, 1000], but got n={n}")
    rng = np.random.default_rng(seed)
    out: list[RuleParams] = []
    while len(out) < n:
        params = _draw(rng)
        if params not in out:
            out.append(params)
    return [(f"rule_{i:03d}", params) for i, params in enumerate(out)]


@SCRIPTS.register("rule_family")
def rule_family(*, seed: int = 0, params: RuleParams | None = None) -> RuleScript:
    """The family at ``params`` (the defaults if None)."""
    return RuleScript(params, seed=seed)


__all__ = ["RuleParams", "RuleScript", "Station", "panel", "rule_family"]
