"""``random``: a uniformly drawn valid command, a sanity baseline.

The type is uniform over the allowed types, then the unit uniform over the units that may
carry it out, then (``attack``) the target uniform over that unit's allowed targets, in the
order the command is chosen (:func:`~uavspec.fleet.scripts.base.command_masks`).
"""

from __future__ import annotations

import numpy as np

from uavspec.fleet.config import FleetGame
from uavspec.fleet.scripts.base import FleetScript, command_masks, sanitise
from uavspec.fleet.scripts.registry import SCRIPTS
from uavspec.fleet.types import Commands, FleetState


def _uniform(mask: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(N,) a uniform index among the True entries of each row of ``mask`` (N, K) (0 if
    none): one uniform draw per row, so the draws do not depend on the masks' contents."""
    counts = mask.sum(axis=1)
    pick = np.floor(rng.random(mask.shape[0]) * counts).astype(np.int64)
    rank = np.cumsum(mask, axis=1) - 1
    hit = mask & (rank == pick[:, None])
    return np.where(counts > 0, hit.argmax(axis=1), 0)


class RandomScript(FleetScript):
    """Uniform valid commands from ``np.random.default_rng(seed)``; :meth:`reset` keeps the
    stream (the draws go on)."""

    def __init__(self, *, seed: int = 0) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, state: FleetState, side: int, game: FleetGame) -> Commands:
        type_mask, unit_mask, target_mask = command_masks(state, side, game)
        rows = np.arange(type_mask.shape[0])
        typ = _uniform(type_mask, self.rng)
        unit = _uniform(unit_mask[rows, typ], self.rng)
        target = _uniform(target_mask[rows, unit], self.rng)
        return sanitise(np.stack([typ, unit, target], axis=1), state, side, game)


@SCRIPTS.register("random")
def random(*, seed: int = 0) -> RandomScript:
    return RandomScript(seed=seed)
