"""A game's dead agents sit out learning: a shared-parameter team whose agent died earlier in
its game gives its learner no replay entry and no PPO sample for the steps it did not play
(the step it died in is learned from)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from uavspec.algos.independent.config import IndependentConfig
from uavspec.algos.independent.trainer import Trainer
from uavspec.envs.multi_vector import GameVectorEnv

NET = {"hidden": [16, 16]}
GAMES = Path(__file__).resolve().parents[1] / "envs"


def _spec(tmp_path: Path) -> Any:
    import sys

    sys.path.insert(0, str(GAMES))
    from game_specs import three_agents

    # blue_1 starts 1-2 m up and the game lasts: blue agents crash while the others play on
    return three_agents(tmp_path, {"termination.max_steps": 40})


def _coordinator(spec: Any, tmp_path: Path, algorithm: dict[str, Any]) -> Trainer:
    roles = {"hunter": {"agents": ["hunter"], "policy": {"kind": "scripted", "script": "hold"}},
             "blue": {"team": "blue", "algorithm": algorithm}}  # fmt: skip
    config = IndependentConfig(num_envs=8, total_timesteps=8 * 40 * 3, roles=roles)
    return Trainer(
        config, lambda n, s: GameVectorEnv(spec, n, seed=s), seed=0, logdir=tmp_path / "run",
        total_timesteps=None, device="cpu", eval_every=None, on_eval=None, progress=False,
    )  # fmt: skip


def _count_in_play(trainer: Trainer, steps: int) -> tuple[int, int]:
    """Steps the coordinator ``steps`` times; (rows played by blue agents, all blue rows)."""
    obs, _ = trainer.env.reset(seed=trainer.seed)
    learner = trainer.learners[0]
    from uavspec.algos.independent.members import stack_rows

    learner.trainer.obs = learner.trainer.observe(stack_rows(obs, learner.agents))
    played = total = 0
    for _ in range(steps):
        played += int(sum(trainer.in_play[a].sum() for a in learner.agents))
        total += 8 * len(learner.agents)
        obs = trainer._step(obs)
    return played, total


def test_an_off_policy_learner_stores_only_the_rows_its_agents_played(tmp_path: Path) -> None:
    sac = {"kind": "sac", "learning_starts": 10_000, "batch_size": 32, "actor": NET, "critic": NET}
    trainer = _coordinator(_spec(tmp_path), tmp_path, sac)
    played, total = _count_in_play(trainer, 60)
    replay = trainer.learners[0].trainer.replay
    assert played < total  # some blue agent died before its game ended
    assert replay.size == played


def test_ppo_learns_from_the_valid_samples_only(tmp_path: Path) -> None:
    ppo = {"kind": "ppo", "num_steps": 40, "num_minibatches": 4, "update_epochs": 1,
           "actor": NET, "critic": NET}  # fmt: skip
    trainer = _coordinator(_spec(tmp_path), tmp_path, ppo)
    learner = trainer.learners[0].trainer
    seen: list[torch.Tensor] = []
    original = learner._minibatches

    def spy() -> list[torch.Tensor]:
        batches = original()
        seen.extend(batches)
        return batches

    learner._minibatches = spy  # type: ignore[method-assign]
    _count_in_play(trainer, 40)  # one rollout: the update runs at its end
    assert seen, "the rollout was not learned from"
    valid = learner.buffer.valid.reshape(-1)
    assert not valid.all()
    used = torch.cat(seen).numpy()
    assert np.all(valid[used]) and len(seen) == 4
    assert len(used) == 4 * (int(valid.sum()) // 4)


def test_with_everyone_in_play_the_minibatches_are_the_unmasked_ones(tmp_path: Path) -> None:
    ppo = {"kind": "ppo", "num_steps": 8, "num_minibatches": 2, "update_epochs": 1,
           "actor": NET, "critic": NET}  # fmt: skip
    learner = _coordinator(_spec(tmp_path), tmp_path, ppo).learners[0].trainer
    state = learner.gens.minibatch.get_state()
    batches = learner._minibatches()
    learner.gens.minibatch.set_state(state)
    order = torch.randperm(learner.config.batch_size, generator=learner.gens.minibatch)
    size = learner.config.minibatch_size
    assert all(torch.equal(b, order[i * size : (i + 1) * size]) for i, b in enumerate(batches))
