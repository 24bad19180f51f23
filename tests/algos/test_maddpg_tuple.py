"""MADDPG with tuple actions (goal_choice): Gumbel-softmax goal heads beside tanh channels, the
critics' inputs, the env's actions, evaluation by argmax, checkpoints, and a two-goal task it
must learn."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from uavspec.algos.common.nets import MixedActor
from uavspec.algos.common.policy import Policy
from uavspec.algos.independent.checkpoint import load_roles
from uavspec.algos.maddpg.config import MADDPGConfig
from uavspec.algos.maddpg.trainer import LiveActor, Trainer
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.errors import CompatibilityError
from uavspec.spec.loader import load_spec

ROOT = Path(__file__).resolve().parents[2]
AIRSTRIKE = ROOT / "specs" / "kallstrom2020" / "airstrike.yaml"
NET = {"hidden": [16, 16]}
SMALL = {"num_envs": 4, "learning_starts": 32, "batch_size": 16, "train_every": 16,
         "log_every": 10_000, "actor": NET, "critic": NET, "eval_episodes": 0}  # fmt: skip

CHOOSE = """\
name: choose_goal
seed: 0
scenario:
  world: {shape: box, x: [-60000, 60000], y: [-60000, 60000], ground: 0.0, ceiling: 10000.0}
  target: {spawn: {kind: fixed, position: [20000, 0, 5000]}, radius: 1.0}
  physics: {dt: 1.0, action_repeat: 1}
  agents:
    - name: chooser
      team: blue
      dynamics: {kind: fixed_wing_planar, control: heading, mach_min: 0.6, mach_max: 0.6,
                 initial_mach: 0.6, n_max: 6.0}
      spawn: {kind: uniform_box, low: [-2000, -2000, 5000], high: [2000, 2000, 5000]}
      yaw_deg: [-180, 180]
      goal_choice:
        goals:
          - {name: buddy, body: buddy}
          - {name: target, body: target}
      sensors:
        - {kind: relative, name: to_target, other: target, quantities: [position],
           position_scale: 40000.0}
        - {kind: relative, name: to_buddy, other: buddy, quantities: [position],
           position_scale: 40000.0}
    - name: buddy
      team: blue
      dynamics: {kind: fixed_wing_planar, control: heading, mach_min: 0.4, mach_max: 0.4,
                 initial_mach: 0.4}
      spawn: {kind: fixed, position: [-20000, 0, 5000]}
      yaw_deg: [180, 180]
      sensors:
        - {kind: relative, name: to_chooser, other: chooser, quantities: [position],
           position_scale: 40000.0}
rewards:
  terms:
    - {kind: distance_progress, name: progress, between: [chooser, target], scale: 1000.0}
termination: {max_steps: 20, target_success: false}
outcomes:
  - {kind: time_limit, name: time_up, winner: tie}
"""
"""The chooser flies towards the target (goal 1) or its buddy 20 km the other way (goal 0) at
a fixed speed, rewarded by its progress towards the target (weight +1) or away from it (-1)."""


@pytest.fixture(scope="module")
def airstrike() -> Any:
    return load_spec(AIRSTRIKE, several_agents=True)


def _trainer(spec: Any, logdir: Path, seed: int = 2, **config: Any) -> Trainer:
    return Trainer(
        MADDPGConfig(**{**SMALL, **config}),
        lambda n, s: GameVectorEnv(spec, n, seed=s),
        seed=seed, logdir=logdir, total_timesteps=None, device="cpu", eval_every=None,
        on_eval=None, progress=False,
    )  # fmt: skip


def _fill(trainer: Trainer, steps: int) -> None:
    obs, _ = trainer.env.reset(seed=trainer.seed)
    for _ in range(steps):
        obs = trainer._step(obs)


@pytest.mark.parametrize("centralised", [True, False])
def test_the_critics_read_every_agents_one_hot_and_speed(
    airstrike: Any, tmp_path: Path, centralised: bool
) -> None:
    trainer = _trainer(airstrike, tmp_path, centralised=centralised)
    assert trainer.discrete == [2, 3] and trainer.act_sizes == [3, 4]  # K + C, C = 1 (speed)
    assert all(isinstance(g.actor, MixedActor) for g in trainer.groups)
    obs_in = sum(trainer.obs_sizes) if centralised else trainer.obs_sizes[0]
    act_in = 7 if centralised else 3
    assert trainer.critic_sizes(0) == (obs_in, act_in)
    assert trainer.critics[0].q[0].in_features == obs_in + act_in  # type: ignore[index]
    _fill(trainer, 12)  # past learning_starts: trains
    assert trainer.updates > 0
    stored = trainer.replay.actions[1][: trainer.replay.size]  # the escort's: one-hot + speed
    one_hot = stored[:, :3]
    assert np.all(np.isin(one_hot, [0.0, 1.0])) and np.all(one_hot.sum(axis=1) == 1.0)
    assert np.all(np.abs(stored[:, 3]) <= 1.0)
    assert len(set(one_hot.argmax(axis=1).tolist())) == 3  # every goal explored


def test_the_gumbel_softmax_passes_the_critics_gradient_to_the_goal_logits(
    airstrike: Any, tmp_path: Path
) -> None:
    trainer = _trainer(airstrike, tmp_path)
    _fill(trainer, 4)
    batch = trainer.replay.sample(16, np.random.default_rng(0))
    actor = trainer.groups[1].actor  # the escort's
    action, raw = trainer._policy_action(1, actor, batch["obs"][1])
    assert action.shape == (16, 4) and raw.shape == (16, 4)
    np.testing.assert_array_equal(action[:, :3].sum(dim=1).detach().numpy(), np.ones(16))
    mine = list(batch["actions"])
    mine[1] = action
    q = trainer.critics[1](*trainer.critic_input(1, batch["obs"], mine))
    (-q.mean()).backward()
    last = actor.mu[-1]
    assert last.weight.grad is not None
    goal_rows, speed_row = last.weight.grad[:3], last.weight.grad[3]
    assert goal_rows.abs().sum() > 0 and speed_row.abs().sum() > 0  # both heads learn


def test_evaluation_takes_the_argmax_and_the_env_gets_the_goal_index(
    airstrike: Any, tmp_path: Path
) -> None:
    trainer = _trainer(airstrike, tmp_path)
    actor = trainer.groups[1].actor
    assert isinstance(actor, MixedActor)
    with torch.no_grad():  # logits that favour goal 2 everywhere
        actor.mu[-1].bias.copy_(torch.tensor([0.0, 0.0, 5.0, 0.3]))
    obs, _ = trainer.env.reset(seed=0)
    live = LiveActor(trainer, trainer.groups[1], "escort")
    act = live.act(obs["escort"])
    logits, pre = actor.heads(trainer.tensor(obs["escort"]))
    np.testing.assert_array_equal(act[:, 0], logits.argmax(dim=1).numpy())
    assert np.all(act[:, 0] == 2.0)
    np.testing.assert_allclose(act[:, 1], torch.tanh(pre[:, 0]).detach().numpy(), rtol=1e-6)
    sampled = live.act(obs["escort"], deterministic=False)  # softmax(5, 0, 0): mostly 2
    assert set(sampled[:, 0].tolist()) <= {0.0, 1.0, 2.0}
    one_hot = np.eye(3, dtype=np.float32)[[2, 0, 1, 2]]
    env = trainer.env_action(1, np.c_[one_hot, [[0.5], [-1.0], [1.0], [0.0]]])
    np.testing.assert_array_equal(env, [[2, 0.5], [0, -1.0], [1, 1.0], [2, 0.0]])
    trainer.env.step({"strike": np.array([[0.0, 0.0]] * 4), "escort": env})  # the env takes it


def test_the_checkpoint_policy_is_the_trainers_actor_and_carries_over(
    airstrike: Any, tmp_path: Path
) -> None:
    trainer = _trainer(airstrike, tmp_path / "a")
    _fill(trainer, 12)
    path = trainer.save(tmp_path / "checkpoint.pt")
    roles = load_roles(path)
    assert set(roles) == {"strike", "escort"}
    policy = roles["escort"].policy
    assert isinstance(policy, Policy) and policy.discrete and policy.action_size == 2
    obs, _ = trainer.env.reset(seed=7)
    live = LiveActor(trainer, trainer.groups[1], "escort")
    np.testing.assert_array_equal(policy.act(obs["escort"]), live.act(obs["escort"]))
    fresh = _trainer(airstrike, tmp_path / "b", seed=9)
    fresh.load_initial(path)
    loaded, trained = fresh.groups[1].actor, trainer.groups[1].actor
    for a, b in zip(loaded.parameters(), trained.parameters(), strict=True):
        assert torch.equal(a, b)
    fewer = load_spec(AIRSTRIKE, {"scenario.agents.1.goal_choice.goals": [
        {"name": "p_ref", "body": "strike", "behind": 5000.0},
        {"name": "target", "body": "target"}]}, several_agents=True)  # fmt: skip
    with pytest.raises(CompatibilityError, match="among 3 goals, this env's among 2"):
        _trainer(fewer, tmp_path / "c").load_initial(path)


@pytest.mark.parametrize(("weight", "right"), [(1.0, 1), (-1.0, 0)])
def test_maddpg_learns_which_goal_is_rewarded(tmp_path: Path, weight: float, right: int) -> None:
    """The same seed (the same initial actor) learns goal 1 where progress to the target is
    rewarded and goal 0 where moving away from it is: an untrained argmax passes one case at
    most."""
    source = tmp_path / "choose.yaml"
    source.write_text(CHOOSE)
    spec = load_spec(source, {"rewards.terms.progress.weight": weight}, several_agents=True)
    net = {"hidden": [32, 32]}
    trainer = _trainer(
        spec, tmp_path / "log", seed=1, num_envs=16, learning_starts=512, batch_size=128,
        train_every=16, actor=net, critic=net, gamma=0.9, total_timesteps=3000,
    )  # fmt: skip
    trainer.train()
    env = GameVectorEnv(spec, 64, seed=99)
    obs, _ = env.reset()
    picks = LiveActor(trainer, trainer.group_of[0], "chooser").act(obs["chooser"])[:, 0]
    assert np.mean(picks == right) >= 0.95
