"""A PettingZoo ``ParallelEnv`` of one fleet game (a :class:`BatchedFleet` of one).

>>> env = FleetParallelEnv(FleetGame(), seed=0)
>>> observations, infos = env.reset()
>>> while env.agents:
...     actions = {agent: env.action_space(agent).sample() for agent in env.agents}
...     observations, rewards, terminations, truncations, infos = env.step(actions)

Agents ``red`` and ``blue``. An observation is a dict of one game's
:class:`~uavspec.fleet.types.FleetObservation` (masks as int8 0/1); an action is
``(type, unit, target)`` of ``MultiDiscrete([T, U_side, U_side])`` (commands that cannot be
carried out are ignored). Both agents leave on the step that ends the game. ``infos[agent]``
holds ``outcome``, ``winner``, the agent's ``score`` and its cumulative ``stats``. Every number
comes from :class:`~uavspec.fleet.env.BatchedFleet` with N = 1 and ``first_game = 0``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from uavspec.fleet._tables import tables
from uavspec.fleet.config import FleetGame
from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.observe import ENTITY_FEATURES, SCALAR_FEATURES
from uavspec.fleet.types import MACRO_ACTIONS, SIDES, FleetObservation

__all__ = ["FleetParallelEnv", "fleet_spaces", "parallel_env"]


def fleet_spaces(game: FleetGame) -> tuple[spaces.Dict, spaces.MultiDiscrete]:
    """One side's observation space (a Dict of one game's arrays) and action space."""
    us, t = tables(game).u_side, len(MACRO_ACTIONS)
    observation = spaces.Dict(
        {
            "entities": spaces.Box(-1.0, 1.0, (2 * us, ENTITY_FEATURES), np.float32),
            "entity_mask": spaces.MultiBinary(2 * us),
            "scalars": spaces.Box(-1.0, 1.0, (SCALAR_FEATURES,), np.float32),
            "type_mask": spaces.MultiBinary(t),
            "unit_mask": spaces.MultiBinary([t, us]),
            "target_mask": spaces.MultiBinary([us, us]),
        }
    )
    return observation, spaces.MultiDiscrete([t, us, us])


def _one(obs: FleetObservation) -> dict[str, np.ndarray]:
    """Game 0 of a batched observation as the Dict space's arrays."""
    return {
        name: (value[0].astype(np.int8) if value.dtype == np.bool_ else value[0].copy())
        for name, value in obs._asdict().items()
    }


class FleetParallelEnv(ParallelEnv[str, dict[str, np.ndarray], np.ndarray]):
    """One game of ``game``; ``seed`` seeds the first reset (a reset's seed restarts it)."""

    metadata = {"render_modes": [], "name": "uavspec_fleet_v0", "is_parallelizable": True}  # noqa: RUF012

    def __init__(self, game: FleetGame, *, seed: int = 0) -> None:
        self.game = game
        self.fleet = BatchedFleet(game, 1, seed)
        self.possible_agents: list[str] = list(SIDES)
        self.agents: list[str] = []
        self.render_mode = None
        per_agent = {a: fleet_spaces(game) for a in SIDES}  # one object per agent, each seeded
        self._observation_spaces = {a: per_agent[a][0] for a in SIDES}
        self._action_spaces = {a: per_agent[a][1] for a in SIDES}

    def observation_space(self, agent: str) -> spaces.Dict:
        """The agent's observation space (the same object every call)."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.MultiDiscrete:
        """The agent's action space (the same object every call)."""
        return self._action_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, dict[str, Any]]]:
        """A new game; a ``seed`` restarts the game's streams from it."""
        if seed is not None:
            self.fleet = BatchedFleet(self.game, 1, seed)
        observations = self.fleet.reset()
        self.agents = list(self.possible_agents)
        return {a: _one(observations[a]) for a in self.agents}, {a: {} for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[
        dict[str, dict[str, np.ndarray]],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:  # fmt: skip
        """One decision of both sides; a side not in ``actions`` commands ``none``."""
        if not self.agents:
            raise RuntimeError("the game is over: call reset()")
        unknown = sorted(set(actions) - set(self.agents))
        if unknown:
            raise KeyError(f"actions for agents not in play {unknown}; in play: {self.agents}")
        commands = {a: np.asarray(actions.get(a, (0, 0, 0)), np.int64).reshape(1, 3) for a in SIDES}
        out = self.fleet.step(commands)
        live = self.agents
        result = (
            {a: _one(out.observations[a]) for a in live},
            {a: float(out.rewards[a][0]) for a in live},
            {a: bool(out.terminated[a][0]) for a in live},
            {a: bool(out.truncated[a][0]) for a in live},
            {a: _info(out.infos, k) for k, a in enumerate(SIDES) if a in live},
        )
        self.agents = [a for a in live if not (result[2][a] or result[3][a])]
        return result


def _info(infos: dict[str, Any], side: int) -> dict[str, Any]:
    return {
        "outcome": str(infos["outcome"][0]),
        "winner": str(infos["winner"][0]),
        "score": float(infos["score"][0, side]),
        "stats": {k: int(v[0, side]) for k, v in infos["stats"].items()},
    }


def parallel_env(game: FleetGame | None = None, *, seed: int = 0) -> FleetParallelEnv:
    """The PettingZoo factory (``parallel_env`` by PettingZoo's naming); the default game if
    ``game`` is None."""
    return FleetParallelEnv(FleetGame() if game is None else game, seed=seed)
