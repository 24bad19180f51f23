"""A PettingZoo ``ParallelEnv`` of one game of a spec of several agents (a batch of one).

>>> env = UavParallelEnv(load_spec("specs/pursuit_1v1.yaml", several_agents=True))
>>> observations, infos = env.reset(seed=0)
>>> while env.agents:
...     actions = {agent: env.action_space(agent).sample() for agent in env.agents}
...     observations, rewards, terminations, truncations, infos = env.step(actions)

``possible_agents`` are the spec's agents in scenario order; ``agents`` those still in play
(an agent leaves on the step that ends its episode: its own event, or the game's outcome).
``infos[agent]`` holds ``reward_terms`` (name -> float, they sum to the reward), ``event``
(the agent's own: success, crash_ground, ..., crash_agent; ``running``), ``team``, and the
game's ``outcome`` (an outcome's name, ``eliminated``, ``all_ended``, ``timeout`` or
``running``) and ``winner`` (a team, ``tie``, or ``""``). Every quantity comes from :class:`~uavspec.envs.game.BatchedGame`
with N = 1, so this env and the batched game give the same numbers for the same seed.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv

from uavspec.envs.game import BatchedGame, gymnasium_spaces
from uavspec.sim.goals import flat_action
from uavspec.spec.models import Spec


class UavParallelEnv(ParallelEnv[str, np.ndarray, Any]):
    """One game of ``spec``; ``seed`` (default: the spec's) seeds the first reset."""

    metadata = {"render_modes": [], "name": "uavspec_game_v0", "is_parallelizable": True}  # noqa: RUF012

    def __init__(self, spec: Spec, *, seed: int | None = None) -> None:
        self.uav_spec = spec
        self._seed = spec.seed if seed is None else seed
        self.game = BatchedGame(spec, 1, self._seed)
        self.possible_agents: list[str] = list(self.game.agents)
        self.agents: list[str] = []
        self.render_mode = None
        self._observation_spaces, self._action_spaces = gymnasium_spaces(self.game.spaces)

    def observation_space(self, agent: str) -> gymnasium.spaces.Box:
        """The agent's observation space (the same object every call)."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> gymnasium.spaces.Space[Any]:
        """The agent's action space (the same object every call): a Box, each channel in
        [-1, 1], or with a goal choice ``Tuple((Discrete(K), Box))``, whose actions are
        ``(goal index, box)``."""
        return self._action_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """A new game; a ``seed`` restarts the game's generators from it."""
        if seed is not None:
            self._seed = seed
            self.game = BatchedGame(self.uav_spec, 1, seed)
        observations = self.game.reset()
        self.agents = list(self.possible_agents)
        infos = {a: {"team": self.game.teams[a]} for a in self.agents}
        return {a: observations[a][0] for a in self.agents}, infos

    def step(self, actions: dict[str, Any]) -> tuple[
        dict[str, np.ndarray],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:  # fmt: skip
        """One decision of every agent in play; agents not in ``actions`` hold zero (goal 0
        and a zero Box with a goal choice)."""
        if not self.agents:
            raise RuntimeError("the game is over: call reset()")
        unknown = sorted(set(actions) - set(self.agents))
        if unknown:
            raise KeyError(f"actions for agents not in play {unknown}; in play: {self.agents}")
        full = {a: self._batched(a, actions.get(a)) for a in self.possible_agents}
        obs, reward, terminated, truncated, infos = self.game.step(full)
        live = self.agents
        out = (
            {a: obs[a][0] for a in live},
            {a: float(reward[a][0]) for a in live},
            {a: bool(terminated[a][0]) for a in live},
            {a: bool(truncated[a][0]) for a in live},
            {a: _info(infos[a], self.game.teams[a]) for a in live},
        )
        self.agents = [a for a in live if not (out[2][a] or out[3][a])]
        return out

    def _batched(self, agent: str, action: Any) -> np.ndarray:
        """One agent's action as the batched game's (1, A) array."""
        space = self.action_space(agent)
        if isinstance(space, gymnasium.spaces.Tuple):
            index, box = (0, np.zeros(space[1].shape or ())) if action is None else action
            return flat_action(np.asarray(index).reshape(1), np.asarray(box).reshape(1, -1))
        if action is None:
            return np.zeros((1, *(space.shape or ())))
        return np.asarray(action, np.float64).reshape(1, -1)


def _info(info: dict[str, Any], team: str) -> dict[str, Any]:
    """One game's info of one agent: arrays of one env as Python scalars."""
    return {
        "reward_terms": {k: float(v[0]) for k, v in info["reward_terms"].items()},
        "event": str(info["event"][0]),
        "outcome": str(info["outcome"][0]),
        "winner": str(info["winner"][0]),
        "team": team,
    }


def parallel_env(spec: Spec, *, seed: int | None = None) -> UavParallelEnv:
    """The PettingZoo factory (``parallel_env`` by PettingZoo's naming)."""
    return UavParallelEnv(spec, seed=seed)


__all__ = ["UavParallelEnv", "parallel_env"]
