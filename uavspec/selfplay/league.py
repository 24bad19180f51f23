"""A round robin of fleet policies and scripts, rated like every league (Bradley-Terry Elo).

Entrants are ``script:NAME`` (a registered script or a panel variant ``rule_NNN``) or the path
of a fleet policy checkpoint (``final.pt``, ``archive/round_0012.pt``, ``pretrain/policy.pt``).
Every ordered pair plays ``games`` games, the first entrant on red; every pairing plays the same
games (one env seed: common random numbers), so pairings differ only by who plays. Policies
sample their commands (seeded per pairing) unless ``deterministic``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch

from uavspec.errors import UavspecError
from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.types import SIDES
from uavspec.selfplay.opponents import Opponent, PolicyOpponent, ScriptOpponent
from uavspec.selfplay.play import play_games
from uavspec.selfplay.policy_io import derived_seed, load_policy
from uavspec.selfplay.scripts import script_named
from uavspec.selfplay.spec import FleetStudy
from uavspec.study.league import Pairing, rate_league

SCRIPT_PREFIX = "script:"


def entrant_player(
    study: FleetStudy, text: str
) -> Callable[[int, np.ndarray, torch.Generator, bool], Opponent]:
    """A builder of ``text``'s player for (side, rows, generator, deterministic); checkpoints
    are loaded once. UavspecError for a missing file or an unknown script."""
    if text.startswith(SCRIPT_PREFIX):
        name = text[len(SCRIPT_PREFIX) :]
        script_named(name, study)  # an unknown name fails here, before any game

        def script(side: int, rows: np.ndarray, _g: torch.Generator, _d: bool) -> Opponent:
            return ScriptOpponent(script_named(name, study), study.game, side, rows)

        return script
    path = Path(text)
    if not path.is_file():
        raise UavspecError(
            f"entrant {text!r} is neither script:NAME nor an existing fleet policy checkpoint"
        )
    net = load_policy(path)[0]

    def policy(side: int, rows: np.ndarray, generator: torch.Generator, det: bool) -> Opponent:
        return PolicyOpponent(net, rows, generator=generator, deterministic=det)

    return policy


def play_fleet_league(
    study: FleetStudy,
    entrants: Sequence[str],
    *,
    games: int,
    seed: int,
    deterministic: bool = False,
    on_pairing: Callable[[Pairing], None] | None = None,
) -> list[Pairing]:
    """Every ordered pairing of ``entrants`` (row-major), ``games`` games each."""
    if len(entrants) < 2:
        raise UavspecError(f"a league needs at least 2 entrants, but got {len(entrants)}")
    if games < 1:
        raise UavspecError(f"games must be >= 1, but got games={games}")
    players = [entrant_player(study, e) for e in entrants]
    rows = np.arange(games)
    out = []
    for i, first in enumerate(players):
        for j, second in enumerate(players):
            if i == j:
                continue
            generator = torch.Generator().manual_seed(derived_seed(seed, i, j))
            env = BatchedFleet(study.game, games, seed)
            results = play_games(
                env,
                [first(0, rows, generator, deterministic)],
                [second(1, rows, generator, deterministic)],
            )
            wins = int((results.winner == 0).sum())
            losses = int((results.winner == 1).sum())
            draws = games - wins - losses
            pairing = Pairing(
                i, j, wins, draws, losses, {SIDES[0]: wins, SIDES[1]: losses, "draw": draws}
            )
            out.append(pairing)
            if on_pairing is not None:
                on_pairing(pairing)
    return out


def run_fleet_league(
    study: FleetStudy,
    entrants: Sequence[str],
    *,
    games: int,
    seed: int,
    deterministic: bool = False,
    **rating: Any,
) -> dict[str, Any]:
    """Play and rate the league (:func:`~uavspec.study.league.rate_league`'s record)."""
    anchor = rating.get("anchor")
    if anchor is not None and anchor not in entrants:
        raise UavspecError(f"anchor must be one of the entrants, but got anchor={anchor!r}")
    pairings = play_fleet_league(
        study, entrants, games=games, seed=seed, deterministic=deterministic
    )
    sides = [{"team": side, "agents": [side]} for side in SIDES]
    return rate_league(
        study.name,
        sides,
        entrants,
        pairings,
        games=games,
        seed=seed,
        deterministic=deterministic,
        **rating,
    )
