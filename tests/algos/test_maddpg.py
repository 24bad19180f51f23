"""MADDPG in games: centralised critics, targets, the critic target, determinism, the game
checkpoint the evaluation machinery plays, and `uavspec run` of a MADDPG study."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from tests.study.study_helpers import HERE, read_results
from uavspec.algos import algorithm_config, train
from uavspec.algos.common.policy import Policy
from uavspec.algos.independent.checkpoint import game_members, load_roles
from uavspec.algos.independent.games import play_evaluation
from uavspec.algos.maddpg.config import MADDPGConfig
from uavspec.algos.maddpg.trainer import Trainer
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.spec.loader import load_spec
from uavspec.study import run_study
from uavspec.study.game_scenarios import evaluate_games, is_game_checkpoint

ROOT = Path(__file__).resolve().parents[2]
PURSUIT = ROOT / "specs" / "pursuit_1v1.yaml"
TINY = HERE / "specs" / "tiny_maddpg.yaml"
NET = {"hidden": [16, 16]}
SMALL = {"num_envs": 8, "learning_starts": 64, "batch_size": 32, "train_every": 32,
         "log_every": 128, "actor": NET, "critic": NET}  # fmt: skip


@pytest.fixture(scope="module")
def spec() -> Any:
    return load_spec(PURSUIT)


def _trainer(spec: Any, tmp_path: Path, **config: Any) -> Trainer:
    return Trainer(
        MADDPGConfig(**{**SMALL, **config}),
        lambda n, s: GameVectorEnv(spec, n, seed=s),
        seed=2,
        logdir=tmp_path,
        total_timesteps=None,
        device="cpu",
        eval_every=None,
        on_eval=None,
        progress=False,
    )


def _fill(trainer: Trainer, steps: int) -> None:
    obs, _ = trainer.env.reset(seed=trainer.seed)
    for _ in range(steps):
        obs = trainer._step(obs)


def test_critics_see_every_agent_when_centralised_and_only_their_own_when_not(
    spec: Any, tmp_path: Path
) -> None:
    env = GameVectorEnv(spec, 1, seed=0)
    obs_sizes = [env.observation_spaces[a].shape[0] for a in env.agents]
    act_sizes = [env.action_spaces[a].shape[0] for a in env.agents]
    central = _trainer(spec, tmp_path / "c")
    own = _trainer(spec, tmp_path / "o", centralised=False)
    try:
        for i in range(len(env.agents)):
            assert central.critics[i].q[0].in_features == sum(obs_sizes) + sum(act_sizes)
            assert own.critics[i].q[0].in_features == obs_sizes[i] + act_sizes[i]
        assert [g.name for g in central.groups] == list(env.agents)
    finally:
        central.close()
        own.close()


def test_the_targets_move_by_tau_after_an_update(spec: Any, tmp_path: Path) -> None:
    trainer = _trainer(spec, tmp_path, learning_starts=10**9, tau=0.25)
    try:
        _fill(trainer, 5)
        batch = trainer.replay.sample(16, np.random.default_rng(0))
        nets = [(g.actor_target, g.actor) for g in trainer.groups]
        nets += list(zip(trainer.critic_targets_nets, trainer.critics, strict=True))
        before = [[p.clone() for p in t.parameters()] for t, _ in nets]
        trainer.update(batch)
        for (target, online), old in zip(nets, before, strict=True):
            for t, s, o in zip(target.parameters(), online.parameters(), old, strict=True):
                torch.testing.assert_close(t, 0.75 * o + 0.25 * s)
            assert any(not torch.equal(t, o) for t, o in zip(target.parameters(), old, strict=True))
    finally:
        trainer.close()


@pytest.mark.parametrize("shared", [False, True])
def test_the_critic_target_is_the_papers(spec: Any, tmp_path: Path, shared: bool) -> None:
    trainer = _trainer(spec, tmp_path, shared_reward=shared, gamma=0.9)
    try:
        g = torch.Generator().manual_seed(0)
        b = 5
        next_obs = [torch.randn(b, d, generator=g) for d in trainer.obs_sizes]
        batch = {
            "obs": [torch.randn(b, d, generator=g) for d in trainer.obs_sizes],
            "actions": [torch.rand(b, a, generator=g) for a in trainer.act_sizes],
            "next_obs": next_obs,
            "rewards": torch.randn(b, 2, generator=g),
            "terminated": torch.tensor([[0, 1], [1, 0], [0, 0], [1, 1], [0, 0]], dtype=torch.float),
        }
        got = trainer.critic_targets(batch)
        with torch.no_grad():
            mu = [trainer.groups[j].actor_target(next_obs[j]) for j in range(2)]
            x = torch.cat([*next_obs, *mu], dim=1)
            for i in range(2):
                q = trainer.critic_targets_nets[i].q(x).squeeze(-1)
                r = batch["rewards"].sum(1) if shared else batch["rewards"][:, i]
                want = r + 0.9 * (1 - batch["terminated"][:, i]) * q
                torch.testing.assert_close(got[:, i], want)
    finally:
        trainer.close()


def test_training_is_deterministic_and_its_checkpoint_plays_evaluation_games(
    spec: Any, tmp_path: Path
) -> None:
    config = MADDPGConfig(**SMALL, total_timesteps=384, eval_episodes=4)

    def run(name: str) -> Any:
        return train(
            config,
            lambda n, s: GameVectorEnv(spec, n, seed=s),
            seed=5,
            logdir=tmp_path / name,
            eval_every=192,
        )

    first, second = run("a"), run("b")
    assert first.final_metrics == second.final_metrics
    text = (tmp_path / "a" / "metrics.jsonl").read_text()
    assert text == (tmp_path / "b" / "metrics.jsonl").read_text()
    assert "pursuer/losses/value_loss" in text and "evader/losses/policy_loss" in text
    assert "eval/win_rate/pursuers" in first.final_metrics
    games = (tmp_path / "a" / "games.jsonl").read_text().splitlines()
    if games:  # each member's training return: the mean of its agents' over the last games
        assert "pursuer/charts/episodic_return" in first.final_metrics

    checkpoint = first.checkpoint
    assert is_game_checkpoint(checkpoint)
    payload = torch.load(checkpoint, weights_only=True)
    assert payload["algorithm"] == "maddpg" and payload["agents"] == {
        "pursuer": ["pursuer"], "evader": ["evader"]
    }  # fmt: skip
    roles = load_roles(checkpoint)
    assert roles["pursuer"].policy.act(np.zeros((3, 13), np.float32)).shape == (3, 4)
    env = GameVectorEnv(spec, 4, seed=0)
    members = game_members(checkpoint, env)
    assert [m.name for m in members] == ["pursuer", "evader"]
    played = play_evaluation(env, members, seed=11)
    assert len(played["winners"]) == 4 and played["lengths"].min() >= 1
    record = evaluate_games(spec, lambda e, s: game_members(checkpoint, e, seed=s),
                            episodes=6, seed=0, num_envs=3)  # fmt: skip
    assert sum(w["count"] for w in record["wins"].values()) + record["ties"]["count"] <= 6


def test_the_checkpoint_policy_acts_as_the_trainers_actor_and_carries_over(
    spec: Any, tmp_path: Path
) -> None:
    trainer = _trainer(spec, tmp_path / "a")
    try:
        _fill(trainer, 20)  # past learning_starts: some updates
        assert trainer.updates > 0
        path = trainer.save(tmp_path / "checkpoint.pt")
        obs = np.random.default_rng(0).normal(size=(6, 13)).astype(np.float32)
        live = trainer.members[0].policies["pursuer"].act(obs)
        policy = Policy.from_payload(trainer.payload()["roles"]["pursuer"], path)
        np.testing.assert_array_equal(policy.act(obs), live)
    finally:
        trainer.close()
    carried = _trainer(spec, tmp_path / "b")
    try:
        carried.load_initial(path)
        np.testing.assert_array_equal(carried.members[0].policies["pursuer"].act(obs), live)
        for q, want in zip(carried.critics, torch.load(path)["critics"].values(), strict=True):
            for name, value in q.state_dict().items():
                assert torch.equal(value, want["qf"][name])
    finally:
        carried.close()


def test_shared_parameters_give_a_role_one_actor(spec: Any, tmp_path: Path) -> None:
    roles = {"everyone": {"agents": ["pursuer", "evader"]}}
    trainer = _trainer(spec, tmp_path, roles=roles)
    try:
        assert [g.name for g in trainer.groups] == ["everyone"]
        _fill(trainer, 12)
        assert trainer.updates > 0 and "everyone/losses/policy_loss" in trainer.losses
    finally:
        trainer.close()
    split = {"everyone": {"agents": ["pursuer", "evader"], "share_parameters": False}}
    trainer = _trainer(spec, tmp_path / "s", roles=split)
    try:
        assert [g.name for g in trainer.groups] == ["everyone.pursuer", "everyone.evader"]
    finally:
        trainer.close()


def test_a_spec_entry_of_kind_maddpg_trains_and_a_study_runs(tmp_path: Path) -> None:
    tiny = load_spec(TINY)
    config = algorithm_config(tiny.algorithms[0])
    assert isinstance(config, MADDPGConfig)
    result = train(config, lambda n, s: GameVectorEnv(tiny, n, seed=s), seed=0,
                   logdir=tmp_path / "train", total_timesteps=256)  # fmt: skip
    assert result.final_metrics["global_step"] == 256

    run_study(TINY, out=tmp_path / "study", progress=False, render=False)
    results = read_results(tmp_path / "study")
    entry = results["algorithms"]["maddpg"]
    evaluation = entry["evaluation"]
    assert evaluation["episodes"] == 16 and set(evaluation["wins"]) == {"pursuers", "evaders"}
    near, full = entry["stages"]
    assert full["trials"][0]["init_from"] == near["trials"][near["selected_slot"]]["checkpoint"]


def test_a_dead_agents_rows_are_terminal_with_reward_zero(spec: Any, tmp_path: Path) -> None:
    trainer = _trainer(spec, tmp_path, learning_starts=10**9)
    step = trainer.env.step

    def evader_dead(actions: Any) -> Any:
        obs, rewards, terminated, truncated, infos = step(actions)
        infos["evader"]["alive"] = np.zeros_like(infos["evader"]["alive"])
        rewards["evader"] = np.zeros_like(rewards["evader"])
        terminated["evader"] = np.zeros_like(terminated["evader"])
        return obs, rewards, terminated, truncated, infos

    try:
        obs, _ = trainer.env.reset(seed=0)
        obs = trainer._step(obs)
        trainer.env.step = evader_dead  # type: ignore[method-assign]
        trainer._step(obs)
        n = trainer.env.num_envs
        evader = trainer.agent_names.index("evader")
        assert not trainer.replay.terminated[n : 2 * n, 1 - evader].all()
        assert trainer.replay.terminated[n : 2 * n, evader].all()
        assert not trainer.replay.rewards[n : 2 * n, evader].any()
    finally:
        trainer.close()


def test_the_straight_through_gumbel_softmax_is_one_hot_forward_and_soft_backward() -> None:
    from uavspec.algos.maddpg.gumbel import gumbel_softmax_st

    logits = torch.tensor([[2.0, 0.0, -1.0]]).repeat(20_000, 1).requires_grad_(True)
    sample = gumbel_softmax_st(logits, 0.5, torch.Generator().manual_seed(0))
    assert torch.equal(sample.sum(-1), torch.ones(20_000)) and set(sample.unique().tolist()) == {
        0.0, 1.0
    }  # fmt: skip
    torch.testing.assert_close(sample.detach().mean(0), logits[0].softmax(-1).detach(),
                               atol=0.015, rtol=0)  # fmt: skip
    again = gumbel_softmax_st(logits, 0.5, torch.Generator().manual_seed(0))
    assert torch.equal(sample, again)
    (sample[:, 0] * 3.0).sum().backward()
    assert logits.grad is not None and logits.grad.abs().sum() > 0
    # the gradient is the relaxed sample's: rows sum to zero (softmax Jacobian)
    torch.testing.assert_close(logits.grad.sum(-1), torch.zeros(20_000), atol=1e-5, rtol=0)
