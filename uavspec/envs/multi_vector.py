"""N games of a spec of several agents with autoreset: the natively batched multi-agent
vector env (what training over games steps; VMAS-style dicts keyed by agent).

>>> env = GameVectorEnv(load_spec("specs/pursuit_1v1.yaml"), num_envs=256, seed=0)
>>> obs, infos = env.reset()                                  # agent -> (N, D)
>>> obs, rewards, terminated, truncated, infos = env.step({a: policy[a](obs[a]) ...})

Autoreset is gymnasium's ``SAME_STEP``: a game that ends is reset at once, ``obs`` holds the
new game's first observation and ``infos[agent]["final_obs"]`` (N, D) the last one (rows
masked by ``infos[agent]["_final_obs"]``). An agent's ``terminated`` / ``truncated`` hold once
per episode, on the step that ended it (its own crash, or the game's end); a dead agent's
later steps until the game ends have reward 0, and ``infos[agent]["alive"]`` (N,) says whether
it was in play during the step (False on those steps, True on its death step).

``infos[agent]`` further holds ``reward_terms`` (name -> (N,)), ``event`` (N,) the agent's own
event and, where its episode ended, ``episode`` (masked by ``_episode``) with ``success``
(its team won the game), ``outcome`` (the game's outcome name; the agent's own event when it
ended before the game), ``winner``, ``r`` and ``l``.
``infos["game"]`` holds ``done`` (N,), and ``outcome`` / ``winner`` (N,) of the games that
ended this step ("" elsewhere) and, with a ``schedule`` (:mod:`uavspec.envs.schedule`),
``schedule`` (path -> (N,) the segment index each game was drawn from; the counts are
``env.game.schedule.episodes`` / ``.steps``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

from uavspec.envs.game import BatchedGame, gymnasium_spaces, teams_of
from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment

Obs = dict[str, np.ndarray]
GAME = "game"
"""The key of the game-level entry of ``infos`` (no agent may take this name)."""


class GameVectorEnv:
    """``num_envs`` games of ``spec`` stepped as arrays; see the module docstring."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}  # noqa: RUF012

    def __init__(
        self,
        spec: Spec,
        num_envs: int,
        *,
        seed: int | None = None,
        schedule: Sequence[ScheduleSegment] = (),
    ) -> None:
        self.uav_spec = spec
        self.num_envs = num_envs
        self._seed = spec.seed if seed is None else seed
        self.parameter_schedule = tuple(schedule)
        self.game = BatchedGame(spec, num_envs, self._seed, schedule=self.parameter_schedule)
        self.agents: tuple[str, ...] = self.game.agents
        if GAME in self.agents:
            raise ValueError(f"no agent may be named {GAME!r} (the game's infos key)")
        self.teams = teams_of(spec)
        self.observation_spaces, self.action_spaces = gymnasium_spaces(self.game.spaces)
        self.observation_layouts = {
            a: [name for name, _ in s.observation_layout] for a, s in self.game.spaces.items()
        }
        self._returns = {a: np.zeros(num_envs) for a in self.agents}
        self._lengths = {a: np.zeros(num_envs, dtype=np.int64) for a in self.agents}
        self._started = False

    def reset(self, *, seed: int | None = None) -> tuple[Obs, dict[str, Any]]:
        """Start every game (with a new ``seed``, the streams start again from it)."""
        if seed is not None and (seed != self._seed or self._started):
            self._seed = seed
            self.game = BatchedGame(
                self.uav_spec, self.num_envs, seed, schedule=self.parameter_schedule
            )
        self._started = True
        for a in self.agents:
            self._returns[a][:] = 0.0
            self._lengths[a][:] = 0
        return self.game.reset(), {}

    def step(
        self, actions: Mapping[str, np.ndarray]
    ) -> tuple[Obs, dict[str, np.ndarray], dict[str, np.ndarray], dict[str, np.ndarray], Any]:
        """One decision in every game: ``actions`` agent -> (N, A) in [-1, 1]."""
        alive_before = self.game.state.alive.copy() if self.game.state is not None else None
        step = self.game.step(actions)
        done = self.game.done.copy()
        infos: dict[str, Any] = {}
        game_outcome = np.where(done, next(iter(step.infos.values()))["outcome"], "")
        game_winner = np.where(done, next(iter(step.infos.values()))["winner"], "")
        for i, a in enumerate(self.agents):
            ended = step.terminated[a] | step.truncated[a]
            self._returns[a] += step.reward[a]
            live = alive_before[:, i] if alive_before is not None else np.ones_like(ended)
            self._lengths[a] += live
            info = dict(step.infos[a])
            info["alive"] = live
            if ended.any():
                info["episode"] = {
                    "r": self._returns[a].copy(),
                    "l": self._lengths[a].copy(),
                    "success": game_winner == self.teams[a],
                    "outcome": np.where(done, game_outcome, info["event"]),
                    "winner": game_winner,
                }
                info["_episode"] = ended
                self._returns[a][ended] = 0.0
                self._lengths[a][ended] = 0
            infos[a] = info
        infos[GAME] = {"done": done, "outcome": game_outcome, "winner": game_winner}
        if self.game.schedule is not None:  # before the reset: the ending games' segments
            infos[GAME]["schedule"] = self.game.scheduled()
        obs = step.observation
        if done.any():
            reset_obs = self.game.reset(done)
            for a in self.agents:
                infos[a]["final_obs"] = obs[a]
                infos[a]["_final_obs"] = done
            obs = reset_obs
        return obs, step.reward, step.terminated, step.truncated, infos

    def close(self) -> None:
        """Nothing to release (the games are arrays)."""


def make_game_vec_env(
    spec: Spec,
    num_envs: int,
    *,
    seed: int | None = None,
    schedule: Sequence[ScheduleSegment] = (),
) -> GameVectorEnv:
    """The batched multi-agent env of ``spec`` (the factory beside
    :func:`~uavspec.envs.factory.make_vec_env`); ``schedule``: a stage's
    ``parameter_schedule`` (:mod:`uavspec.envs.schedule`)."""
    return GameVectorEnv(spec, num_envs, seed=seed, schedule=schedule)


__all__ = ["GAME", "GameVectorEnv", "make_game_vec_env"]
