"""Behaviour cloning from scripted play: the ``pretrain`` stage (Song et al. 2023, Sec. 1.3.1).

A teacher script plays red against scripted opponents; every live decision step gives a sample
(red's observation, the teacher's command). The policy is fitted by minimising the negative
log-likelihood of the teacher's commands: cross-entropy summed over the discrete heads the
command's type uses (the paper's KL to the expert's one-hot distribution). Reported: the heads'
accuracy on held-out games and the cloned policy's win rate against its teacher.

Samples whose teacher command the masks forbid (a script and the masks disagreeing) would have
zero probability; they are dropped and counted (``pretrain/dropped``), never fitted.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from uavspec.algos.common.entity_nets import EntityActorCritic, behaviour_cloning_loss, fleet_batch
from uavspec.algos.common.seeding import set_determinism
from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.types import FleetObservation
from uavspec.selfplay.archive import write_json_atomic
from uavspec.selfplay.evaluate import versus
from uavspec.selfplay.opponents import ScriptOpponent, script_opponents
from uavspec.selfplay.play import play_games
from uavspec.selfplay.policy_io import (
    build_policy,
    derived_seed,
    game_sizes,
    load_policy,
    save_policy,
)
from uavspec.selfplay.pools import spread
from uavspec.selfplay.scripts import script_named
from uavspec.selfplay.spec import FleetStudy


@dataclass(frozen=True)
class Demonstrations:
    """S decision steps of a teacher: observations and its commands (S, 3)."""

    obs: FleetObservation
    actions: np.ndarray

    def __len__(self) -> int:
        return len(self.actions)


class DemonstrationRecorder:
    """A :data:`~uavspec.selfplay.play.Record` keeping red's live steps."""

    def __init__(self) -> None:
        self.obs: list[FleetObservation] = []
        self.actions: list[np.ndarray] = []

    def __call__(
        self, obs: FleetObservation, commands: np.ndarray, reward: np.ndarray, live: np.ndarray
    ) -> None:
        self.obs.append(FleetObservation(*(field[live] for field in obs)))
        self.actions.append(commands[live])

    def demonstrations(self) -> Demonstrations:
        obs = FleetObservation(*(np.concatenate(f) for f in zip(*self.obs, strict=True)))
        return Demonstrations(obs, np.concatenate(self.actions))


def select(demos: Demonstrations, rows: np.ndarray) -> Demonstrations:
    return Demonstrations(FleetObservation(*(f[rows] for f in demos.obs)), demos.actions[rows])


def clone(
    net: EntityActorCritic,
    train: Demonstrations,
    *,
    epochs: int,
    minibatch: int,
    learning_rate: float,
    generator: torch.Generator,
) -> list[dict[str, float | None]]:
    """Fit ``net`` to ``train`` by minibatch Adam; one metrics dict per epoch (loss, accuracy):
    each the mean over the epoch's minibatches where it is defined (a head's accuracy is not in
    a minibatch without a command that uses the head), None where it never is."""
    optimiser = torch.optim.Adam(net.parameters(), lr=learning_rate)
    history = []
    size = len(train)
    for _ in range(epochs):
        order = torch.randperm(size, generator=generator).numpy()
        values: dict[str, list[float]] = {}
        for start in range(0, size, minibatch):
            part = select(train, order[start : start + minibatch])
            loss, metrics = behaviour_cloning_loss(
                net, fleet_batch(part.obs, torch.device("cpu")), torch.from_numpy(part.actions)
            )
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            for name, value in {"loss": float(loss.detach()), **metrics}.items():
                values.setdefault(name, []).append(float(value))
        history.append({name: _mean_defined(v) for name, v in values.items()})
    return history


def _mean_defined(values: list[float]) -> float | None:
    defined = [v for v in values if math.isfinite(v)]
    return sum(defined) / len(defined) if defined else None


@torch.no_grad()
def accuracy(net: EntityActorCritic, demos: Demonstrations) -> dict[str, float | None]:
    """The heads' accuracy (and the loss) of ``net`` on ``demos``; None for a head no command
    of ``demos`` uses."""
    loss, metrics = behaviour_cloning_loss(
        net, fleet_batch(demos.obs, torch.device("cpu")), torch.from_numpy(demos.actions)
    )
    measured = {"loss": float(loss), **{name: float(value) for name, value in metrics.items()}}
    return {name: value if math.isfinite(value) else None for name, value in measured.items()}


def record_teacher(study: FleetStudy, games: int, seed: int) -> Demonstrations:
    """The teacher's live decision steps (on red) in ``games`` games against the cloning
    stage's opponents (spread evenly over them)."""
    stage = study.pretrain
    assert stage is not None
    env = BatchedFleet(study.game, games, seed)
    teacher = ScriptOpponent(script_named(stage.teacher, study), study.game, 0, np.arange(games))
    names = spread(stage.opponents, games)
    recorder = DemonstrationRecorder()
    play_games(env, [teacher], script_opponents(study, names, side=1), record=recorder)
    return recorder.demonstrations()


def run_pretrain(study: FleetStudy, folder: Path) -> tuple[EntityActorCritic, dict[str, Any]]:
    """The ``pretrain`` stage in ``folder``: record, clone, test; reuses a finished stage."""
    stage = study.pretrain
    if stage is None:
        raise ValueError("run_pretrain needs a study with a pretrain section")
    policy_path, report_path = folder / "policy.pt", folder / "report.json"
    if policy_path.is_file() and report_path.is_file():
        return load_policy(policy_path)[0], json.loads(report_path.read_text(encoding="utf-8"))
    set_determinism(study.ppo.torch_threads)
    held_out = max(1, round(stage.games * stage.held_out)) if stage.held_out > 0 else 0
    train = record_teacher(study, stage.games - held_out, derived_seed(study.seed, 31))
    sizes = game_sizes(study.game)
    net = build_policy(
        sizes, study.ppo.net, torch.Generator().manual_seed(derived_seed(study.seed, 1))
    )
    keep = net.valid(
        fleet_batch(train.obs, torch.device("cpu")), torch.from_numpy(train.actions)
    ).numpy()
    history = clone(
        net,
        select(train, np.flatnonzero(keep)),
        epochs=stage.epochs,
        minibatch=stage.minibatch,
        learning_rate=stage.learning_rate,
        generator=torch.Generator().manual_seed(derived_seed(study.seed, 33)),
    )
    net.eval()
    report: dict[str, Any] = {
        "samples": int(keep.sum()),
        "dropped": int((~keep).sum()),
        "train": history[-1],
        "history": history,
    }
    if held_out:
        test = record_teacher(study, held_out, derived_seed(study.seed, 35))
        report["held_out"] = accuracy(net, test)
    report["versus_teacher"] = versus(
        study, net, stage.teacher, stage.test_games, derived_seed(study.seed, 37)
    )
    save_policy(policy_path, net, sizes, study.ppo.net, stage="pretrain")
    write_json_atomic(report_path, report)
    return net, report
