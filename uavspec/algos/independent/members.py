"""The members of a game's training: learners (an algorithm's trainer fed the rows of its
agents) and fixed policies (scripts, frozen checkpoints). Both act for their agents' rows,
agent-major: rows ``[k * N, (k + 1) * N)`` are agent ``agents[k]`` in the N games."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode

from uavspec.algos.api import build_trainer
from uavspec.algos.common.trainer import BaseTrainer
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.errors import CompatibilityError
from uavspec.policies.base import GameView, Policy
from uavspec.spec.base import StrictModel


def stack_rows(per_agent: dict[str, np.ndarray], agents: tuple[str, ...]) -> np.ndarray:
    """The rows of ``agents`` (each (N, ...)) stacked agent-major to (k * N, ...)."""
    if len(agents) == 1:
        return per_agent[agents[0]]
    return np.concatenate([per_agent[a] for a in agents], axis=0)


def split_rows(rows: np.ndarray, agents: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The inverse of :func:`stack_rows`."""
    if len(agents) == 1:
        return {agents[0]: rows}
    return dict(zip(agents, np.split(rows, len(agents)), strict=True))


def stack_infos(infos: dict[str, Any], agents: tuple[str, ...], n: int) -> dict[str, Any]:
    """One infos dict for the rows of ``agents``: ``reward_terms``, ``final_obs`` and
    ``episode`` (with their masks) stacked like the observations."""
    if len(agents) == 1:
        return dict(infos[agents[0]])
    mine = [infos[a] for a in agents]
    out: dict[str, Any] = {
        "reward_terms": {
            t: np.concatenate([i["reward_terms"][t] for i in mine]) for t in mine[0]["reward_terms"]
        }
    }
    if "_final_obs" in mine[0]:
        out["final_obs"] = np.concatenate([i["final_obs"] for i in mine])
        out["_final_obs"] = np.concatenate([i["_final_obs"] for i in mine])
    if any("_episode" in i for i in mine):
        keys = next(i["episode"] for i in mine if "episode" in i).keys()
        out["_episode"] = np.concatenate([i.get("_episode", np.zeros(n, bool)) for i in mine])
        out["episode"] = {
            k: np.concatenate(
                [i["episode"][k] if "episode" in i else _blank(i, k, n) for i in mine]
            )
            for k in keys
        }
    return out


def _blank(info: dict[str, Any], key: str, n: int) -> np.ndarray:
    return np.zeros(n, dtype=object if key in ("outcome", "winner") else float)


class RoleSlot(gymnasium.vector.VectorEnv):
    """What a learner's trainer sees as its env: the spaces of its rows, nothing to step (the
    game's coordinator steps the games and feeds the learner)."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}  # noqa: RUF012

    def __init__(
        self,
        observation_space: gymnasium.spaces.Box,
        action_space: gymnasium.spaces.Box,
        num_envs: int,
        layout: list[str],
    ) -> None:
        self.num_envs = num_envs
        self.single_observation_space = observation_space
        self.single_action_space = action_space
        self.observation_layout = layout

    def step(self, actions: Any) -> Any:
        raise RuntimeError("a role's learner is stepped by its game, not by itself")

    def reset(self, **kwargs: Any) -> Any:
        raise RuntimeError("a role's learner is reset by its game, not by itself")

    def close(self, **kwargs: Any) -> None:
        """Nothing to release."""


@dataclass
class Learner:
    """A role's learner: an algorithm's trainer whose env is the rows of ``agents``."""

    name: str
    agents: tuple[str, ...]
    trainer: BaseTrainer
    losses: dict[str, list[float]]

    def act(self, obs: dict[str, np.ndarray], view: Any = None) -> dict[str, np.ndarray]:
        """Exploration actions for the current rows (the trainer holds their observations)."""
        return split_rows(np.clip(self.trainer.act(self.trainer.obs), -1.0, 1.0), self.agents)

    def deterministic(self, obs: dict[str, np.ndarray], views: Any = None) -> dict[str, np.ndarray]:
        rows = stack_rows(obs, self.agents)
        return split_rows(self.trainer.deterministic_action(rows), self.agents)

    def evaluate(
        self, obs: dict[str, np.ndarray], views: Any = None, *, deterministic: bool = True
    ) -> dict[str, np.ndarray]:
        """Evaluation actions: a learner evaluates deterministically (sampling would draw from
        its exploration stream); freeze it into a :class:`Fixed` to sample."""
        if not deterministic:
            raise ValueError(
                f"role {self.name!r} is learning: its evaluation games are deterministic"
            )
        return self.deterministic(obs, views)


@dataclass
class Fixed:
    """A role played by fixed policies (scripts, frozen checkpoints): one per agent."""

    name: str
    agents: tuple[str, ...]
    policies: dict[str, Policy]

    @property
    def needs_view(self) -> bool:
        """Whether a policy reads the games' state (scripts do; checkpoints do not)."""
        return any(getattr(p, "needs_view", True) for p in self.policies.values())

    def act(self, obs: dict[str, np.ndarray], views: dict[str, GameView]) -> dict[str, np.ndarray]:
        return self.deterministic(obs, views)

    def deterministic(
        self, obs: dict[str, np.ndarray], views: dict[str, GameView]
    ) -> dict[str, np.ndarray]:
        return self.evaluate(obs, views, deterministic=True)

    def evaluate(
        self, obs: dict[str, np.ndarray], views: dict[str, GameView], *, deterministic: bool = True
    ) -> dict[str, np.ndarray]:
        """Each agent's action: its policy's mean (``deterministic``) or a sample from its
        policy's own seeded stream (scripts are deterministic either way)."""
        return {
            a: np.asarray(
                self.policies[a].act(obs[a], deterministic=deterministic, view=views.get(a)),
                np.float32,
            )
            for a in self.agents
        }


def member_groups(env: Any, roles: Mapping[str, Any]) -> list[tuple[str, tuple[str, ...], str]]:
    """``(member name, its agents, role name)`` for the ``roles`` of a game ``env``: a role's
    ``agents``, or every agent of its ``team``; one member for all of them
    (``share_parameters``) or one per agent, named ``<role>.<agent>``. CompatibilityError for
    an unknown agent or team, an agent in two roles, or an agent in none."""
    out: list[tuple[str, tuple[str, ...], str]] = []
    claimed: dict[str, str] = {}
    for role_name, role in roles.items():
        agents = role.agents or tuple(a for a in env.agents if env.teams[a] == role.team)
        unknown = [a for a in agents if a not in env.agents]
        if unknown or not agents:
            what = f"agents {unknown}" if unknown else f"team {role.team!r} (no agent)"
            raise CompatibilityError(f"role {role_name!r} names {what} not in the game")
        for a in agents:
            if a in claimed:
                raise CompatibilityError(
                    f"agent {a!r} is in roles {claimed[a]!r} and {role_name!r}"
                )
            claimed[a] = role_name
        if role.share_parameters or len(agents) == 1:
            out.append((role_name, tuple(agents), role_name))
        else:
            out += [(f"{role_name}.{a}", (a,), role_name) for a in agents]
    missing = [a for a in env.agents if a not in claimed]
    if missing:
        raise CompatibilityError(
            f"agents {', '.join(missing)} have no role: every agent needs a learner or a "
            "fixed policy"
        )
    return out


def build_learner(
    name: str,
    agents: tuple[str, ...],
    config: StrictModel,
    env: GameVectorEnv,
    *,
    seed: int,
    logdir: Path,
    total_timesteps: int,
    device: str,
) -> Learner:
    """The algorithm's trainer for ``agents``' rows (their spaces must be equal; Box
    actions: a goal choice's tuple action is MADDPG's, CompatibilityError here)."""
    first = agents[0]
    tuples = [a for a in agents if not isinstance(env.action_spaces[a], gymnasium.spaces.Box)]
    if tuples:
        raise CompatibilityError(
            f"role {name!r}: agent {tuples[0]!r} has a tuple action (goal_choice), but "
            "independent learners take Box actions: train it with kind: maddpg (centralised: "
            "false for independent DDPG learners)"
        )
    for a in agents[1:]:
        if (
            env.observation_spaces[a].shape != env.observation_spaces[first].shape
            or env.action_spaces[a].shape != env.action_spaces[first].shape
        ):
            raise ValueError(
                f"role {name!r} shares parameters between {first!r} and {a!r}, whose "
                f"observation or action sizes differ: set share_parameters: false"
            )
    rows = env.num_envs * len(agents)
    slot = RoleSlot(
        env.observation_spaces[first],
        env.action_spaces[first],
        rows,
        env.observation_layouts[first],
    )
    trainer: BaseTrainer = build_trainer(
        config,
        lambda num_envs, seed: slot,
        seed=seed,
        logdir=logdir,
        total_timesteps=total_timesteps,
        device=device,
        eval_every=None,
        on_eval=None,
        progress=False,
    )
    return Learner(name, agents, trainer, {})


__all__ = [
    "Fixed",
    "Learner",
    "RoleSlot",
    "build_learner",
    "split_rows",
    "stack_infos",
    "stack_rows",
]
