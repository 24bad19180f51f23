"""One agent's view of a game whose other agents are driven by fixed policies.

The learner sees a plain one-agent env, so a one-agent trainer (SB3, uavspec's own) trains one
side of a game unchanged:

>>> spec = load_spec("specs/pursuit_1v1.yaml", several_agents=True)
>>> facts = spec_facts(spec)
>>> evader = make_policy(policy_source({"kind": "scripted", "script": "evade",
...                                     "other": "pursuer"}), agent="evader", facts=facts,
...                      base_dir=Path("."), seed=0)
>>> env = GameAgentEnv(spec, "pursuer", {"evader": evader}, seed=0)     # gymnasium.Env
>>> venv = GameAgentVectorEnv(spec, "pursuer", {"evader": evader}, 64, seed=0)  # VectorEnv

Each step, every other agent's policy acts on its own observation and
:meth:`~uavspec.envs.game.BatchedGame.view` (deterministically); then the game steps. The
agent's episode is its episode in the game: it ends when the agent's own event ends it (a crash,
success) or the game's outcome does; the game then starts over (its other agents may still
have been in play).

``infos``, every step: ``reward_terms`` (the agent's, name -> value; they sum to the reward),
``reward_vector`` and ``outcome`` ("running" while the episode goes on). At the end of an
episode, ``episode`` (masked by ``_episode`` in the vector env) holds ``r`` (return), ``l``
(length), ``outcome`` (the game's outcome name, or the agent's own event where that ended its
episode while the game went on), ``event`` (the agent's own event), ``result`` (``win``: the
agent's team won; ``loss``: another team won; ``tie``; ``none``: no team won, the game ended
without a winner or the agent's own event ended its episode first) and ``success``
(``result == "win"``). The vector env
autoresets in gymnasium's ``SAME_STEP`` mode: the last observation of a finished episode is in
``infos["final_obs"]``, masked by ``infos["_final_obs"]``.

Randomness is the game's alone (scripts draw nothing; checkpoints act deterministically), so
:class:`GameAgentEnv` and a :class:`GameAgentVectorEnv` of one env give the same trajectories
for the same seed and actions.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv

from uavspec.envs.game import Action, BatchedGame, action_space
from uavspec.errors import UavspecError
from uavspec.policies.base import Policy
from uavspec.sim.goals import flat_action
from uavspec.spec.models import Spec


class _AgentGame:
    """N games seen by ``agent``: the others' actions come from ``opponents``; no autoreset."""

    def __init__(
        self, spec: Spec, agent: str, opponents: Mapping[str, Policy], num_envs: int, seed: int
    ) -> None:
        self.game = BatchedGame(spec, num_envs, seed)
        agents = self.game.agents
        if agent not in agents:
            raise UavspecError(f"no agent named {agent!r}; agents: {', '.join(agents)}")
        others = [a for a in agents if a != agent]
        missing = [a for a in others if a not in opponents]
        extra = sorted(set(opponents) - set(others))
        if missing or extra:
            raise UavspecError(
                f"the view of agent {agent!r} needs a policy for every other agent"
                f" ({', '.join(others)}), but got policies for {', '.join(opponents) or 'none'}"
            )
        self.agent = agent
        self.team = self.game.teams[agent]
        self.opponents = {a: opponents[a] for a in others}
        self.spaces = self.game.spaces[agent]
        self._obs: dict[str, np.ndarray] = {}

    def reset(self, mask: np.ndarray | None = None) -> np.ndarray:
        """The agent's observations (N, D) after resetting the games of ``mask`` (all: None)."""
        self._obs = self.game.reset(mask)
        return self._obs[self.agent]

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step every game with ``action`` (N, A) for the agent and the opponents' actions:
        the agent's observation, reward, terminated, truncated and info (N rows each)."""
        mine = action if isinstance(action, tuple) else np.asarray(action, dtype=np.float64)
        actions: dict[str, Action] = {self.agent: mine}
        for name, policy in self.opponents.items():
            actions[name] = policy.act(self._obs[name], view=self.game.view(name))
        out = self.game.step(actions)
        self._obs = out.observation
        a = self.agent
        return out.observation[a], out.reward[a], out.terminated[a], out.truncated[a], out.infos[a]

    def result(self, info: Mapping[str, Any]) -> np.ndarray:
        """(N,) ``win``, ``loss``, ``tie`` or ``none`` for the agent, from the game's winner."""
        winner = np.asarray(info["winner"], dtype=object)
        return np.where(
            winner == self.team,
            "win",
            np.where(winner == "tie", "tie", np.where(winner == "", "none", "loss")),
        ).astype(object)


def _outcome(info: Mapping[str, Any]) -> np.ndarray:
    """(N,) the game's outcome, or the agent's own event where the game is still running."""
    outcome = np.asarray(info["outcome"], dtype=object)
    return np.where(outcome == "running", info["event"], outcome).astype(object)


class GameAgentVectorEnv(VectorEnv):
    """N games of ``spec`` seen by ``agent``; see the module docstring for ``infos``.

    ``opponents``: a :class:`~uavspec.policies.base.Policy` for every other agent. ``seed``
    (default: the spec's) seeds the games; ``autoreset_mode`` must be ``SAME_STEP``.
    """

    def __init__(
        self,
        spec: Spec,
        agent: str,
        opponents: Mapping[str, Policy],
        num_envs: int,
        *,
        seed: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
    ) -> None:
        mode = AutoresetMode(autoreset_mode)
        if mode != AutoresetMode.SAME_STEP:
            raise ValueError(f"autoreset_mode must be SAME_STEP, but got {mode.name}")
        self.uav_spec = spec
        self.agent = agent
        self.num_envs = num_envs
        self._opponents = dict(opponents)
        self.core = _AgentGame(
            spec, agent, opponents, num_envs, spec.seed if seed is None else seed
        )
        self.autoreset_mode = mode
        self.metadata = {"autoreset_mode": mode}
        s = self.core.spaces
        self.single_observation_space = gymnasium.spaces.Box(
            s.observation_low, s.observation_high, (s.observation_size,), np.float32
        )
        self.single_action_space = action_space(s)  # a Tuple for a goal choice
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_layout = s.observation_layout
        self.action_names = s.action_names
        self._return = np.zeros(num_envs)
        self._length = np.zeros(num_envs, dtype=np.int64)

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """New games; an int ``seed`` restarts the games' generators from it."""
        if seed is not None:
            if not isinstance(seed, int):
                raise ValueError("GameAgentVectorEnv takes one int seed for the whole batch")
            self.core = _AgentGame(self.uav_spec, self.agent, self._opponents, self.num_envs, seed)
        obs = self.core.reset()
        self._return[:] = 0.0
        self._length[:] = 0
        return obs, {}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.core.step(actions)
        self._return += reward
        self._length += 1
        done = terminated | truncated
        outcome = np.where(done, _outcome(info), "running").astype(object)
        infos: dict[str, Any] = {
            "reward_terms": info["reward_terms"],
            "reward_vector": info["reward_vector"],
            "outcome": outcome,
        }
        if done.any():
            result = np.where(done, self.core.result(info), "").astype(object)
            infos["episode"] = {
                "r": np.where(done, self._return, 0.0),
                "l": np.where(done, self._length, 0),
                "success": done & (result == "win"),
                "outcome": outcome,
                "event": np.where(done, info["event"], "running").astype(object),
                "result": result,
            }
            infos["_episode"] = done
            self._return[done], self._length[done] = 0.0, 0
            infos["final_obs"] = obs.copy()
            infos["_final_obs"] = done
            obs = obs.copy()
            obs[done] = self.core.reset(done)[done]
        return obs, reward.copy(), terminated.copy(), truncated.copy(), infos


class GameAgentEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """One game of ``spec`` seen by ``agent`` (a batch of one; no autoreset: call ``reset``);
    ``opponents`` and ``seed`` as for :class:`GameAgentVectorEnv`. ``info`` holds the vector
    env's entries of the one game as Python scalars (``episode`` at the episode's end)."""

    metadata = {"render_modes": []}  # noqa: RUF012

    def __init__(
        self, spec: Spec, agent: str, opponents: Mapping[str, Policy], *, seed: int | None = None
    ) -> None:
        self.uav_spec = spec
        self.agent = agent
        self._opponents = dict(opponents)
        self._seed = spec.seed if seed is None else seed
        self.core = _AgentGame(spec, agent, opponents, 1, self._seed)
        s = self.core.spaces
        self.observation_space = gymnasium.spaces.Box(
            s.observation_low, s.observation_high, (s.observation_size,), np.float32
        )
        self.action_space = action_space(s)  # a Tuple for a goal choice: (goal, box)
        self.observation_layout = s.observation_layout
        self.action_names = s.action_names
        self._return, self._length = 0.0, 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """A new game; a ``seed`` restarts the game's generators from it."""
        super().reset(seed=seed)
        if seed is not None:
            self.core = _AgentGame(self.uav_spec, self.agent, self._opponents, 1, seed)
        obs = self.core.reset()
        self._return, self._length = 0.0, 0
        return obs[0], {"outcome": "running"}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if isinstance(action, tuple):  # a goal choice's (goal, box)
            batched = flat_action(np.asarray(action[0]).reshape(1), np.asarray(action[1]))
        else:
            batched = np.asarray(action, dtype=np.float64).reshape(1, -1)
        obs, reward, terminated, truncated, info = self.core.step(batched)
        done = bool(terminated[0] or truncated[0])
        self._return += float(reward[0])
        self._length += 1
        out: dict[str, Any] = {
            "reward_terms": {k: float(v[0]) for k, v in info["reward_terms"].items()},
            "reward_vector": info["reward_vector"][0].copy(),
            "outcome": str(_outcome(info)[0]) if done else "running",
        }
        if done:
            result = str(self.core.result(info)[0])
            out["episode"] = {
                "r": self._return,
                "l": self._length,
                "success": result == "win",
                "outcome": out["outcome"],
                "event": str(info["event"][0]),
                "result": result,
            }
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), out


__all__ = ["GameAgentEnv", "GameAgentVectorEnv"]
