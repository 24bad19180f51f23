"""A training round's data: the learner's decision steps with their advantages.

:class:`LearnerActor` is the learner as an :class:`~uavspec.selfplay.opponents.Opponent` that
keeps what PPO needs of each step (log-probability, value, recurrent state); :func:`collect`
plays a round with it on red and returns the live steps, flattened, with GAE advantages
(a finished game's last step is terminal: its time limit is observed, so it is no truncation).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from uavspec.algos.common.entity_nets import EntityActorCritic, LSTMState, fleet_batch
from uavspec.algos.common.returns import gae
from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.types import FleetObservation, FleetState
from uavspec.selfplay.opponents import Opponent
from uavspec.selfplay.play import GameResults, play_games


class LearnerActor:
    """The learner sampling commands in every game, remembering each step for the update."""

    def __init__(
        self, net: EntityActorCritic, num_games: int, *, generator: torch.Generator
    ) -> None:
        self.net = net
        self.rows = np.arange(num_games)
        self.generator = generator
        self.hidden = net.initial_state(num_games)
        self.log_probs: list[np.ndarray] = []
        self.values: list[np.ndarray] = []
        self.hiddens: list[LSTMState | None] = []

    @torch.no_grad()
    def act(self, state: FleetState, obs: FleetObservation) -> np.ndarray:
        self.hiddens.append(self.hidden)
        actions, log_prob, value, self.hidden = self.net.act(
            fleet_batch(obs, torch.device("cpu")), self.hidden, generator=self.generator
        )
        self.log_probs.append(log_prob.numpy().astype(np.float64))
        self.values.append(value.numpy().astype(np.float64))
        return actions.numpy()


@dataclass(frozen=True)
class Samples:
    """S live decision steps of a round, flattened in (step, game) order."""

    obs: FleetObservation
    actions: np.ndarray
    log_prob: np.ndarray
    value: np.ndarray
    rewards: np.ndarray
    advantages: np.ndarray
    returns: np.ndarray
    hidden: LSTMState | None

    def __len__(self) -> int:
        return len(self.actions)


class _Recorder:
    def __init__(self) -> None:
        self.obs: list[FleetObservation] = []
        self.actions: list[np.ndarray] = []
        self.rewards: list[np.ndarray] = []
        self.live: list[np.ndarray] = []

    def __call__(
        self, obs: FleetObservation, commands: np.ndarray, reward: np.ndarray, live: np.ndarray
    ) -> None:
        self.obs.append(obs)
        self.actions.append(commands)
        self.rewards.append(np.asarray(reward, dtype=np.float64))
        self.live.append(live.copy())


def _stack_hidden(hiddens: list[LSTMState | None], live: np.ndarray) -> LSTMState | None:
    """The recurrent state before each live step, flattened like the samples."""
    if hiddens[0] is None:
        return None
    mask = torch.from_numpy(live.reshape(-1))
    h = torch.stack([state[0] for state in hiddens if state is not None])
    c = torch.stack([state[1] for state in hiddens if state is not None])
    return h.reshape(-1, h.shape[-1])[mask], c.reshape(-1, c.shape[-1])[mask]


def collect(
    env: BatchedFleet,
    learner: LearnerActor,
    blue: Sequence[Opponent],
    *,
    gamma: float,
    gae_lambda: float,
) -> tuple[Samples, GameResults]:
    """Play one round (learner on red), return its live steps with advantages, and results."""
    recorder = _Recorder()
    results = play_games(env, [learner], blue, record=recorder)
    live = np.stack(recorder.live)  # (T, N)
    rewards = np.where(live, np.stack(recorder.rewards), 0.0)
    values = np.where(live, np.stack(learner.values), 0.0)
    # A game's last live step is terminal; steps after it are dead and carry nothing.
    following = np.zeros_like(live)
    following[:-1] = live[1:]
    terminated = (~following).astype(np.float64)
    next_values = np.zeros_like(values)
    next_values[:-1] = values[1:]
    advantages = gae(rewards, values, next_values, terminated, terminated, gamma, gae_lambda)
    flat = live.reshape(-1)

    def flatten(arrays: list[np.ndarray]) -> np.ndarray:
        stacked = np.stack(arrays)
        return stacked.reshape(-1, *stacked.shape[2:])[flat]

    obs = FleetObservation(*(flatten([o[i] for o in recorder.obs]) for i in range(6)))
    samples = Samples(
        obs=obs,
        actions=flatten(recorder.actions),
        log_prob=flatten(learner.log_probs),
        value=values.reshape(-1)[flat],
        rewards=rewards.reshape(-1)[flat],
        advantages=advantages.reshape(-1)[flat],
        returns=(advantages + values).reshape(-1)[flat],
        hidden=_stack_hidden(learner.hiddens, live),
    )
    return samples, results
