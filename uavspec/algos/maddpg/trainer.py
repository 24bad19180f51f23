"""MADDPG (Lowe et al. 2017) in the games of a spec: the game loop, logs, evaluation games and
game metrics are the independent coordinator's (:mod:`uavspec.algos.independent.trainer`);
this module supplies the learners.

Every member (a role, or ``<role>.<agent>`` without parameter sharing) has a deterministic
tanh actor ``μ(o)`` on its agent's own observation; every agent ``i`` has a critic
``Q_i(o_1..o_M, a_1..a_M)`` (``centralised``; otherwise ``Q_i(o_i, a_i)``: independent DDPG
through the same code), both with Polyak-averaged targets. One joint replay buffer stores
every agent's observation, action, reward, true next observation (``final_obs`` where a game
ended) and termination, step by step.

Critic target: ``y_i = r_i + γ (1 - d_i) Q'_i(o', μ'_1(o'_1)..μ'_M(o'_M))`` (``r_i`` the sum
of every agent's reward with ``shared_reward``). Actor loss of agent ``i``:
``-Q_i(o, a_1..μ(o_i)..a_M) + action_reg · mean(pre-tanh²)``, the other agents' actions from
the buffer (as the paper); a shared actor sums the losses of its agents. A dead agent's rows
until its game ends are terminal with reward 0 (as the independent coordinator feeds them).

Tuple actions (an agent with ``goal_choice``: ``Discrete(K) x Box(C)``): the actor is a
:class:`~uavspec.algos.common.nets.MixedActor` (K logits and C tanh channels); replay and
critics hold the one-hot of the goal and the C channels (K + C values); the target actions and
the actor loss take a straight-through Gumbel-softmax sample of the logits
(``gumbel_temperature``, as the original code's discrete actions), ``action_reg`` weighs the
mean square of the logits and pre-tanh values together; exploration samples the goal from the
Gumbel-softmax (before ``learning_starts``: uniformly) and adds the Gaussian noise to the C
channels; evaluation takes the argmax.

Behaviour: uniform random actions before ``learning_starts`` game steps, then
``clip(μ(o) + N(0, σ²), -1, 1)``; after ``learning_starts``, every ``train_every`` game steps
(summed over the games) runs ``gradient_steps`` updates, each on one minibatch sampled for all
agents. ``metrics.jsonl`` adds ``<agent>/losses/value_loss``, ``<agent>/losses/qf_values`` and
``<member>/losses/policy_loss`` and ``<member>/charts/episodic_return`` (over the last 100
games) to the game metrics. The checkpoint is a game checkpoint: each
member's part is a one-agent DDPG-style policy (``actor_spec`` deterministic), the critics
under ``critics``.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import gymnasium
import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from uavspec.algos.api import MakeEnv
from uavspec.algos.common.checkpoint import (
    check_compatible,
    load_checkpoint,
    load_module_state,
)
from uavspec.algos.common.episodes import final_observations
from uavspec.algos.common.nets import (
    DeterministicActor,
    MixedActor,
    QCritic,
    adam,
    frozen,
    polyak_update,
)
from uavspec.algos.common.policy import to_env_action
from uavspec.algos.common.seeding import make_generators, resolve_device
from uavspec.algos.independent.checkpoint import role_payloads
from uavspec.algos.independent.members import Fixed, Learner, member_groups
from uavspec.algos.independent.trainer import Trainer as GameTrainer
from uavspec.algos.maddpg.config import MADDPGConfig
from uavspec.envs.multi_vector import GAME
from uavspec.errors import CompatibilityError, DivergenceError
from uavspec.sim.goals import flat_action

Batch = dict[str, Any]
"""``obs``, ``actions``, ``next_obs``: lists (one (B, D_i) tensor per agent); ``rewards``,
``terminated``: (B, M) tensors."""


class JointReplay:
    """A ring of the last ``capacity`` joint transitions of M agents."""

    def __init__(
        self, capacity: int, obs_sizes: list[int], act_sizes: list[int], device: torch.device
    ) -> None:
        self.capacity, self.device = capacity, device
        self.obs = [np.zeros((capacity, d), np.float32) for d in obs_sizes]
        self.next_obs = [np.zeros((capacity, d), np.float32) for d in obs_sizes]
        self.actions = [np.zeros((capacity, a), np.float32) for a in act_sizes]
        self.rewards = np.zeros((capacity, len(obs_sizes)), np.float32)
        self.terminated = np.zeros((capacity, len(obs_sizes)), np.float32)
        self.position = 0
        self.size = 0

    def add(
        self,
        obs: list[np.ndarray],
        actions: list[np.ndarray],
        rewards: np.ndarray,
        next_obs: list[np.ndarray],
        terminated: np.ndarray,
    ) -> None:
        """Store N joint transitions (per-agent lists of (N, ...), rewards and terminated
        (N, M)), overwriting the oldest."""
        index = (self.position + np.arange(rewards.shape[0])) % self.capacity
        for store, values in ((self.obs, obs), (self.next_obs, next_obs), (self.actions, actions)):
            for array, value in zip(store, values, strict=True):
                array[index] = value
        self.rewards[index] = rewards
        self.terminated[index] = terminated
        self.position = int(index[-1] + 1) % self.capacity
        self.size = min(self.size + rewards.shape[0], self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator) -> Batch:
        """``batch_size`` joint transitions drawn uniformly with replacement, as tensors."""
        index = rng.integers(0, self.size, size=batch_size)

        def t(array: np.ndarray) -> torch.Tensor:
            return torch.from_numpy(array[index]).to(self.device)

        return {
            "obs": [t(a) for a in self.obs],
            "actions": [t(a) for a in self.actions],
            "next_obs": [t(a) for a in self.next_obs],
            "rewards": t(self.rewards),
            "terminated": t(self.terminated),
        }


@dataclass
class ActorGroup:
    """One actor (a member of the game) and the agents it acts for."""

    name: str
    agents: tuple[str, ...]
    actor: DeterministicActor | MixedActor
    actor_target: DeterministicActor | MixedActor
    optimizer: torch.optim.Adam


class LiveActor:
    """The current deterministic actor of a group as a game policy (what evaluation games and
    :class:`~uavspec.algos.independent.members.Fixed` members call)."""

    needs_view = False

    def __init__(self, trainer: Trainer, group: ActorGroup, agent: str) -> None:
        self.trainer, self.group = trainer, group
        self.discrete, box = action_parts(trainer.env.action_spaces[agent])
        self.low = box.low.astype(np.float64)
        self.high = box.high.astype(np.float64)
        self.generator = torch.Generator(device=trainer.torch_device).manual_seed(trainer.seed)

    @torch.no_grad()
    def act(self, obs: np.ndarray, *, deterministic: bool = True, view: Any = None) -> np.ndarray:
        """Env actions (N, A): a tuple action's goal index is the argmax (``deterministic``)
        or a sample of the goal head's softmax."""
        x = self.trainer.tensor(obs)
        if not self.discrete:
            action = self.group.actor(x).cpu().numpy()
            return to_env_action(action, self.low, self.high).astype(np.float32)
        flat = self.group.actor.act(x, deterministic, self.generator).cpu().numpy()
        flat[:, 1:] = to_env_action(flat[:, 1:], self.low, self.high)
        return flat.astype(np.float32)


def flat_size(space: gymnasium.spaces.Space[Any]) -> int:
    """The width of an agent's flat env action: the Box's, or 1 + C of a tuple action."""
    k, box = action_parts(space)
    return int(box.shape[0]) + (1 if k else 0)


def action_parts(space: gymnasium.spaces.Space[Any]) -> tuple[int, gymnasium.spaces.Box]:
    """``(K, box)`` of an agent's action space: K goals of a ``Tuple((Discrete(K), Box))``,
    or 0 for a Box (the space itself)."""
    if isinstance(space, gymnasium.spaces.Tuple):
        return int(cast(gymnasium.spaces.Discrete, space[0]).n), cast(
            gymnasium.spaces.Box, space[1]
        )
    return 0, cast(gymnasium.spaces.Box, space)


class Trainer(GameTrainer):
    """See the module docstring and :func:`uavspec.algos.train` for the arguments."""

    maddpg: MADDPGConfig

    def __init__(self, config: MADDPGConfig, make_env: MakeEnv, **options: Any) -> None:
        self.maddpg = config
        self.losses: dict[str, list[float]] = {}
        self.recent_returns: deque[np.ndarray] = deque(maxlen=100)
        super().__init__(cast(Any, config), make_env, **options)

    # --- members and networks ------------------------------------------------------------

    def _groups(self) -> list[tuple[str, tuple[str, ...]]]:
        """(member name, its agents): the roles resolved like the independent coordinator's;
        without roles every agent is a member of its own."""
        env, roles = self.env, self.maddpg.roles
        if roles is None:
            return [(a, (a,)) for a in env.agents]
        return [(name, agents) for name, agents, _ in member_groups(env, roles)]

    def _members(self) -> list[Learner | Fixed]:
        c, env = self.maddpg, self.env
        self.torch_device = resolve_device(self.device)
        self.gens = make_generators(self.seed, self.torch_device)
        g, dev = self.gens.init, self.torch_device
        self.agent_names: tuple[str, ...] = tuple(env.agents)
        self.obs_sizes = [int(env.observation_spaces[a].shape[0]) for a in self.agent_names]
        parts = [action_parts(env.action_spaces[a]) for a in self.agent_names]
        self.discrete = [k for k, _ in parts]  # K goals of a tuple action, else 0
        self.box_bounds = [
            (box.low.astype(np.float64), box.high.astype(np.float64)) for _, box in parts
        ]
        self.act_sizes = [k + int(box.shape[0]) for k, box in parts]  # one-hot + channels
        self.groups: list[ActorGroup] = []
        self.group_of: list[ActorGroup] = []
        by_agent: dict[str, ActorGroup] = {}
        for name, agents in self._groups():
            first = self.agent_names.index(agents[0])
            for a in agents[1:]:
                k = self.agent_names.index(a)
                if (self.obs_sizes[k], self.act_sizes[k], self.discrete[k]) != (
                    self.obs_sizes[first],
                    self.act_sizes[first],
                    self.discrete[first],
                ):
                    raise ValueError(
                        f"role {name!r} shares parameters between {agents[0]!r} and {a!r}, "
                        "whose observation or action sizes differ: set share_parameters: false"
                    )
            sizes = (self.obs_sizes[first], self.act_sizes[first], c.actor.hidden)
            actor: DeterministicActor | MixedActor = (
                MixedActor(*sizes, c.actor.activation, generator=g, discrete=self.discrete[first])
                if self.discrete[first]
                else DeterministicActor(*sizes, c.actor.activation, generator=g)
            ).to(dev)
            group = ActorGroup(
                name,
                agents,
                actor,
                copy.deepcopy(actor),
                adam(list(actor.parameters()), c.actor_lr),
            )
            self.groups.append(group)
            by_agent.update(dict.fromkeys(agents, group))
        self.group_of = [by_agent[a] for a in self.agent_names]
        self.critics: list[QCritic] = []
        for i in range(len(self.agent_names)):
            obs_in, act_in = self.critic_sizes(i)
            self.critics.append(
                QCritic(obs_in, act_in, c.critic.hidden, c.critic.activation, generator=g).to(dev)
            )
        self.critic_targets_nets = [copy.deepcopy(q) for q in self.critics]
        self.critic_optimizers = [adam(list(q.parameters()), c.critic_lr) for q in self.critics]
        self.replay = JointReplay(c.buffer_size, self.obs_sizes, self.act_sizes, dev)
        self.phases_done = 0
        self.updates = 0
        return [
            Fixed(gr.name, gr.agents, {a: LiveActor(self, gr, a) for a in gr.agents})
            for gr in self.groups
        ]

    def critic_sizes(self, i: int) -> tuple[int, int]:
        """(observation, action) input sizes of agent ``i``'s critic."""
        if self.maddpg.centralised:
            return sum(self.obs_sizes), sum(self.act_sizes)
        return self.obs_sizes[i], self.act_sizes[i]

    def critic_input(
        self, i: int, obs: list[torch.Tensor], actions: list[torch.Tensor]
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """What agent ``i``'s critic reads: every agent's observations and actions (in the
        game's agent order), or its own only (``centralised: false``)."""
        if self.maddpg.centralised:
            return torch.cat(obs, dim=-1), torch.cat(actions, dim=-1)
        return obs[i], actions[i]

    def tensor(self, array: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(array, dtype=torch.float32, device=self.torch_device)

    # --- acting and storing --------------------------------------------------------------

    @torch.no_grad()
    def behaviour(self, obs: dict[str, np.ndarray]) -> list[np.ndarray]:
        """Exploration actions in [-1, 1] of every agent (uniform before learning_starts)."""
        c, gen, n = self.maddpg, self.gens.actions, self.env.num_envs
        out = []
        for i, (a, size, group) in enumerate(
            zip(self.agent_names, self.act_sizes, self.group_of, strict=True)
        ):
            k = self.discrete[i]
            if k:
                out.append(self._mixed_behaviour(group, obs[a], k, size).cpu().numpy())
                continue
            if self.global_step < c.learning_starts:
                action = torch.rand((n, size), generator=gen, device=self.torch_device) * 2 - 1
            else:
                action = group.actor(self.tensor(obs[a]))
                noise = torch.randn(action.shape, generator=gen, device=self.torch_device)
                action = (action + c.exploration_noise * noise).clamp(-1.0, 1.0)
            out.append(action.cpu().numpy())
        return out

    def _mixed_behaviour(
        self, group: ActorGroup, obs: np.ndarray, k: int, size: int
    ) -> torch.Tensor:
        """(N, K + C) exploration of a tuple action: a uniform goal and channels before
        ``learning_starts``, then the Gumbel-softmax sample of the goal head and the tanh
        channels with Gaussian noise; the goal as a one-hot."""
        c, gen, n, dev = self.maddpg, self.gens.actions, obs.shape[0], self.torch_device
        if self.global_step < c.learning_starts:
            index = torch.randint(0, k, (n,), generator=gen, device=dev)
            box = torch.rand((n, size - k), generator=gen, device=dev) * 2 - 1
            return torch.cat([F.one_hot(index, k).to(box.dtype), box], dim=1)
        actor = cast(MixedActor, group.actor)
        action, _ = actor.relaxed(self.tensor(obs), c.gumbel_temperature, gen)
        noise = torch.randn((n, size - k), generator=gen, device=dev)
        box = (action[:, k:] + c.exploration_noise * noise).clamp(-1.0, 1.0)
        return torch.cat([action[:, :k], box], dim=1)

    def env_action(self, i: int, action: np.ndarray) -> np.ndarray:
        """Agent ``i``'s env action of its replay action (N, K + C): the Box rescaled, or a
        tuple action's flat (N, 1 + C), the goal index (argmax of the one-hot) first."""
        low, high = self.box_bounds[i]
        k = self.discrete[i]
        if not k:
            return to_env_action(action, low, high).astype(np.float32)
        box = to_env_action(action[:, k:], low, high)
        return flat_action(action[:, :k].argmax(axis=1), box).astype(np.float32)

    def _step(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        env, names = self.env, self.agent_names
        actions = self.behaviour(obs)
        env_actions = {
            a: self.env_action(i, x) for i, (a, x) in enumerate(zip(names, actions, strict=True))
        }
        next_obs, rewards, terminated, _, infos = env.step(env_actions)
        real_next = [
            np.asarray(final_observations(next_obs[a], infos[a]), np.float32) for a in names
        ]
        done = np.stack([terminated[a] | ~infos[a]["alive"] for a in names], axis=1)
        reward = np.stack([rewards[a] for a in names], axis=1)
        self.replay.add(
            [np.asarray(obs[a], np.float32) for a in names], actions, reward, real_next, done
        )
        self.global_step += env.num_envs
        self._count_games(rewards, infos)
        self._train_due()
        return next_obs

    # --- learning ------------------------------------------------------------------------

    def _train_due(self) -> None:
        """The training phases due since the last step (one per ``train_every`` game steps
        once past ``learning_starts``)."""
        c = self.maddpg
        phases = self.global_step // c.train_every - self.phases_done
        self.phases_done += phases
        if self.global_step < c.learning_starts or self.replay.size == 0:
            return
        for _ in range(phases * c.gradient_steps):
            metrics = self.update(self.replay.sample(c.batch_size, self.gens.replay))
            for name, value in metrics.items():
                number = float(value)
                if not math.isfinite(number):
                    raise DivergenceError(
                        f"{name} is {number} at step {self.global_step}; lower the learning "
                        "rates or check the rewards"
                    )
                self.losses.setdefault(name, []).append(number)

    @torch.no_grad()
    def critic_targets(self, batch: Batch) -> torch.Tensor:
        """``y`` (B, M): ``r_i + γ (1 - d_i) Q'_i(o', μ'_1(o'_1)..μ'_M(o'_M))``."""
        c = self.maddpg
        next_obs = batch["next_obs"]
        next_actions = [
            self._policy_action(i, group.actor_target, o)[0]
            for i, (group, o) in enumerate(zip(self.group_of, next_obs, strict=True))
        ]
        rewards = batch["rewards"]
        if c.shared_reward:
            rewards = rewards.sum(dim=1, keepdim=True).expand_as(rewards)
        columns = []
        for i, target in enumerate(self.critic_targets_nets):
            q_next = target(*self.critic_input(i, next_obs, next_actions))
            columns.append(rewards[:, i] + c.gamma * (1.0 - batch["terminated"][:, i]) * q_next)
        return torch.stack(columns, dim=1)

    def _policy_action(
        self, i: int, actor: nn.Module, obs: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """``(action, raw)`` of agent ``i``'s ``actor`` in the losses: ``tanh(μ(o))`` and its
        pre-tanh values, or a tuple action's straight-through Gumbel-softmax one-hot and tanh
        channels with the logits and pre-tanh values (the minibatch generator's noise)."""
        if self.discrete[i]:
            return cast(MixedActor, actor).relaxed(
                obs, self.maddpg.gumbel_temperature, self.gens.minibatch
            )
        pre = cast(DeterministicActor, actor).mu(obs)
        return torch.tanh(pre), pre

    def _step_optimizer(self, optimizer: torch.optim.Adam, module: nn.Module, loss: Any) -> None:
        optimizer.zero_grad()
        loss.backward()
        if self.maddpg.max_grad_norm is not None:
            nn.utils.clip_grad_norm_(module.parameters(), self.maddpg.max_grad_norm)
        optimizer.step()

    def update(self, batch: Batch) -> dict[str, torch.Tensor]:
        """One gradient step of every critic, then of every actor, then the targets."""
        c = self.maddpg
        target = self.critic_targets(batch)
        obs, actions = batch["obs"], batch["actions"]
        metrics: dict[str, torch.Tensor] = {}
        for i, (agent, critic) in enumerate(zip(self.agent_names, self.critics, strict=True)):
            q = critic(*self.critic_input(i, obs, actions))
            loss = F.mse_loss(q, target[:, i])
            self._step_optimizer(self.critic_optimizers[i], critic, loss)
            metrics[f"{agent}/losses/value_loss"] = loss.detach()
            metrics[f"{agent}/losses/qf_values"] = q.mean().detach()
        for group in self.groups:
            total = torch.zeros((), device=self.torch_device)
            for agent in group.agents:
                i = self.agent_names.index(agent)
                mine = list(actions)
                mine[i], pre = self._policy_action(i, group.actor, obs[i])
                with frozen(self.critics[i]):
                    q = self.critics[i](*self.critic_input(i, obs, mine))
                total = total - q.mean() + c.action_reg * pre.pow(2).mean()
            self._step_optimizer(group.optimizer, group.actor, total)
            metrics[f"{group.name}/losses/policy_loss"] = total.detach()
        for group in self.groups:
            polyak_update(group.actor_target, group.actor, c.tau)
        for critic_target, critic in zip(self.critic_targets_nets, self.critics, strict=True):
            polyak_update(critic_target, critic, c.tau)
        self.updates += 1
        return metrics

    # --- logging -------------------------------------------------------------------------

    def _count_games(self, rewards: dict[str, np.ndarray], infos: dict[str, Any]) -> None:
        """The coordinator's game log, and the returns (M,) of the last 100 finished games."""
        done = infos[GAME]["done"]
        if done.any():
            step = np.stack([rewards[a] for a in self.agent_names], axis=1)
            self.recent_returns.extend((self.game_returns + step)[done])
        super()._count_games(rewards, infos)

    def _recent(self) -> dict[str, float]:
        """The game metrics and each member's ``<member>/charts/episodic_return`` (the mean
        return of its agents over the last 100 finished games) and ``success_rate`` (its
        team's win rate)."""
        out = super()._recent()
        if self.recent_returns:
            returns = np.stack(list(self.recent_returns))
            for group in self.groups:
                columns = [self.agent_names.index(a) for a in group.agents]
                out[f"{group.name}/charts/episodic_return"] = float(returns[:, columns].mean())
                team = self.env.teams[group.agents[0]]
                out[f"{group.name}/charts/success_rate"] = out.get(f"charts/win_rate/{team}", 0.0)
        return out

    def _log(self, start: float) -> None:
        import time

        import psutil

        elapsed = time.perf_counter() - start
        metrics = {**self._recent(), **self._schedule_metrics()}
        metrics.update({k: float(np.mean(v)) for k, v in sorted(self.losses.items())})
        self.losses.clear()
        metrics["perf/sps"] = self.global_step / max(elapsed, 1e-9)
        metrics["perf/wall_time_s"] = elapsed
        metrics["perf/cpu_percent"] = float(psutil.cpu_percent(None))
        self.logger.log(self.global_step, metrics)

    # --- checkpoints ---------------------------------------------------------------------

    def role_payload(self, group: ActorGroup) -> dict[str, Any]:
        """The one-agent checkpoint dict of a member's actor (``Policy.from_payload`` reads it)."""
        first = group.agents[0]
        k, box = action_parts(self.env.action_spaces[first])
        c = self.maddpg
        actor_spec: dict[str, Any] = {
            "type": "mixed" if k else "deterministic",
            "obs_size": int(self.env.observation_spaces[first].shape[0]),
            "act_size": k + int(box.shape[0]),
            "hidden": list(c.actor.hidden),
            "activation": c.actor.activation,
        }
        if k:
            actor_spec["discrete"] = k
        return {
            "algorithm": c.kind,
            "config": c.model_dump(mode="json"),
            "observation_size": int(self.env.observation_spaces[first].shape[0]),
            "action_size": flat_size(self.env.action_spaces[first]),
            "action_low": box.low.astype(np.float64).tolist(),
            "action_high": box.high.astype(np.float64).tolist(),
            "observation_layout": list(self.env.observation_layouts[first]),
            "actor_spec": actor_spec,
            "modules": {
                "actor": group.actor.state_dict(),
                "actor_target": group.actor_target.state_dict(),
            },
            "obs_normalizer": None,
            "global_step": self.global_step,
        }

    def payload(self) -> dict[str, Any]:
        return {
            "algorithm": self.maddpg.kind,
            "config": self.maddpg.model_dump(mode="json"),
            "agents": {g.name: list(g.agents) for g in self.groups},
            "roles": {g.name: self.role_payload(g) for g in self.groups},
            "critics": {
                a: {"qf": q.state_dict(), "qf_target": t.state_dict()}
                for a, q, t in zip(
                    self.agent_names, self.critics, self.critic_targets_nets, strict=True
                )
            },
            "global_step": self.global_step,
        }

    def load_initial(self, path: Path) -> None:
        """Start every actor (and critic) from a MADDPG game checkpoint (``init_from``); a
        member or agent the checkpoint lacks starts fresh. CompatibilityError for a one-agent
        checkpoint, another algorithm or other sizes."""
        payload = load_checkpoint(path)
        roles = role_payloads(payload, path)
        for group in self.groups:
            part = roles.get(group.name)
            if part is None:
                continue
            try:
                space = self.env.action_spaces[group.agents[0]]
                check_compatible(
                    part,
                    algorithm=self.maddpg.kind,
                    observation_size=int(self.env.observation_spaces[group.agents[0]].shape[0]),
                    action_size=flat_size(space),
                )
                goals = int(part.get("actor_spec", {}).get("discrete", 0))
                if goals != action_parts(space)[0]:
                    raise CompatibilityError(
                        f"its actor chooses among {goals} goals, this env's among "
                        f"{action_parts(space)[0]} (0: a Box action)"
                    )
                modules = part["modules"]
                load_module_state(group.actor, modules["actor"], "actor")
                load_module_state(
                    group.actor_target, modules.get("actor_target", modules["actor"]), "actor"
                )
            except CompatibilityError as error:
                raise CompatibilityError(f"role {group.name!r}: {error}") from None
        critics = payload.get("critics", {})
        for agent, critic, target in zip(
            self.agent_names, self.critics, self.critic_targets_nets, strict=True
        ):
            if agent in critics:
                load_module_state(critic, critics[agent]["qf"], f"critic of {agent}")
                load_module_state(target, critics[agent]["qf_target"], f"critic of {agent}")


__all__ = ["JointReplay", "LiveActor", "Trainer", "action_parts", "flat_size"]
