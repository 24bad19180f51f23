"""N fleet games at once: seeded streams, reset by mask, step by both sides' commands.

>>> env = BatchedFleet(FleetGame(), num_envs=64, seed=0)
>>> obs = env.reset()                                    # {"red": FleetObservation, "blue": ...}
>>> out = env.step({"red": red_commands, "blue": blue_commands})   # (N, 3) int64 each
>>> env.reset(env.done)                                  # no autoreset: the caller resets

Game j draws from its own streams, ``np.random.SeedSequence(seed, spawn_key=(first_game + j,))``
(that is ``SeedSequence(seed).spawn(...)[first_game + j]``) spawned into a spawn stream and a
kill-roll stream, so the same seed gives identical arrays and game j of a batch equals
``BatchedFleet(game, 1, seed, first_game=j)``.

Rewards (per :class:`~uavspec.fleet.config.RewardModel`): ``score_scale ·`` (the change of the
own score minus the enemy's) plus ``win`` / ``loss`` / ``draw`` on the step that ends the game;
zero-sum when ``loss = -win`` and ``draw = 0``. The time limit is a rule that decides the
outcome, so a game ended by it is *terminated*, never truncated (``truncated`` is always
False). A game stays done (zero rewards, terminated True) until it is reset.
"""

from __future__ import annotations

from dataclasses import fields, replace
from typing import Any, NamedTuple

import numpy as np

from uavspec.fleet import sim
from uavspec.fleet.config import FleetGame
from uavspec.fleet.observe import observe
from uavspec.fleet.types import SIDES, Commands, FleetObservation, FleetState

__all__ = ["STATISTICS", "BatchedFleet", "FleetStep"]

STATISTICS: tuple[str, ...] = (
    "fighters_lost",
    "ships_lost",
    "units_destroyed",
    "ships_destroyed",
    "missiles_fired",
)
"""Cumulative per-game, per-side counts in ``infos["stats"]`` (Table 2 of Song et al. 2023
with the score and the win beside them)."""


class FleetStep(NamedTuple):
    """One step of N games; every dict is keyed by side name ("red", "blue").

    ``observations`` :class:`FleetObservation` each; ``rewards`` (N,) float; ``terminated``
    and ``truncated`` (N,) bool; ``infos``: ``outcome`` (N,) str (``running``,
    ``carrier_sunk``, ``time_limit``), ``winner`` (N,) str (``red``, ``blue``, ``draw``, or
    ``""`` while running), ``ended`` (N,) bool (ended on this step), ``score`` (N, 2) and
    ``stats`` name -> (N, 2) int64 cumulative (:data:`STATISTICS`), side 0 first.
    """

    observations: dict[str, FleetObservation]
    rewards: dict[str, np.ndarray]
    terminated: dict[str, np.ndarray]
    truncated: dict[str, np.ndarray]
    infos: dict[str, Any]


def _put(state: FleetState, rows: np.ndarray, part: FleetState) -> FleetState:
    """``state`` with games ``rows`` replaced by the games of ``part`` (new arrays)."""
    changes = {}
    for f in fields(state):
        if f.name in ("kind", "role", "side"):
            continue
        a = getattr(state, f.name).copy()
        a[rows] = getattr(part, f.name)
        changes[f.name] = a
    return replace(state, **changes)


class BatchedFleet:
    """``num_envs`` games of ``game``; ``state`` is the current :class:`FleetState` (read it,
    e.g. for scripted opponents; do not modify its arrays)."""

    def __init__(self, game: FleetGame, num_envs: int, seed: int, *, first_game: int = 0) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be >= 1, but got num_envs={num_envs}")
        if first_game < 0:
            raise ValueError(f"first_game must be >= 0, but got first_game={first_game}")
        self.game = game
        self.num_envs = num_envs
        streams = [
            np.random.SeedSequence(seed, spawn_key=(first_game + j,)).spawn(2)
            for j in range(num_envs)
        ]
        self._spawn = [np.random.default_rng(s[0]) for s in streams]
        self._rolls = [np.random.default_rng(s[1]) for s in streams]
        self.state: FleetState = sim.initial(game, num_envs, self._spawn)
        self.stats = {k: np.zeros((num_envs, 2), np.int64) for k in STATISTICS}
        self._started = False

    @property
    def done(self) -> np.ndarray:
        """(N,) bool: the games that have ended (until reset)."""
        return self.state.done.copy()

    def reset(self, mask: np.ndarray | None = None) -> dict[str, FleetObservation]:
        """New games where ``mask`` (N,) bool is True (every game if None; the first reset
        must be of every game); returns both sides' observations of all N games."""
        if mask is None or not self._started:
            if mask is not None and not np.all(mask):
                raise ValueError("the first reset must reset every game (mask=None)")
            mask = np.ones(self.num_envs, np.bool_)
            if self._started:
                self.state = sim.initial(self.game, self.num_envs, self._spawn)
            self._started = True
        else:
            mask = np.asarray(mask, np.bool_).reshape(self.num_envs)
            rows = np.flatnonzero(mask)
            if rows.size:
                part = sim.initial(self.game, rows.size, [self._spawn[i] for i in rows])
                self.state = _put(self.state, rows, part)
        for v in self.stats.values():
            v[mask] = 0
        return self._observe()

    def _observe(self) -> dict[str, FleetObservation]:
        seen = sim.detected(self.game, self.state)
        return {name: observe(self.game, self.state, k, seen) for k, name in enumerate(SIDES)}

    def step(self, commands: dict[str, Commands]) -> FleetStep:
        """One decision step of every game with ``commands["red"]`` and ``commands["blue"]``
        (N, 3) int64 each; done games stay as they are."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        missing = sorted(set(SIDES) - set(commands))
        if missing:
            raise KeyError(
                f"commands must name both sides {list(SIDES)}, but got {sorted(commands)}"
            )
        old = self.state
        self.state, events = sim.transition(
            self.game, old, commands["red"], commands["blue"], self._rolls
        )
        new = self.state
        ended = new.done & ~old.done
        self._accumulate(events)
        rw = self.game.reward
        delta = new.score - old.score
        rewards = {}
        for k, name in enumerate(SIDES):
            r = rw.score_scale * (delta[:, k] - delta[:, 1 - k])
            end = np.select(
                [new.winner == k, new.winner == 1 - k, new.winner == 2],
                [rw.win, rw.loss, rw.draw],
                0.0,
            )
            rewards[name] = r + np.where(ended, end, 0.0)
        terminated = {name: new.done.copy() for name in SIDES}
        truncated = {name: np.zeros(self.num_envs, np.bool_) for name in SIDES}
        return FleetStep(self._observe(), rewards, terminated, truncated, self._infos(ended))

    def _accumulate(self, e: sim.StepEvents) -> None:
        self.stats["fighters_lost"] += e.fighters_lost
        self.stats["ships_lost"] += e.ships_lost
        self.stats["units_destroyed"] += e.fighters_destroyed + e.ships_destroyed
        self.stats["ships_destroyed"] += e.ships_destroyed
        self.stats["missiles_fired"] += e.missiles_fired

    def _infos(self, ended: np.ndarray) -> dict[str, Any]:
        s = self.state
        t = sim.tables(self.game)
        sunk = ~s.alive[:, t.carriers].any(axis=2).all(axis=1)
        outcome = np.where(~s.done, "running", np.where(sunk, "carrier_sunk", "time_limit"))
        names = np.array([*SIDES, "draw", ""])
        return {
            "outcome": outcome,
            "winner": names[s.winner],
            "ended": ended,
            "score": s.score.copy(),
            "stats": {k: v.copy() for k, v in self.stats.items()},
        }
