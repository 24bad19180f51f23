"""SAC v1 (``value_network``, Haarnoja et al. 2018): its targets and losses against explicit
torch computations, deterministic training, learning, checkpoints and carry-over."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
from algo_envs import make_pendulum
from algo_fast_configs import fast_config, fast_trainer
from gymnasium.vector import VectorEnv

from uavspec.algos import load_policy, train
from uavspec.algos.common.checkpoint import load_checkpoint
from uavspec.spec.models import AlgorithmSpec

V1 = {"value_network": True, "autotune": False}
V1_MODULES = ["actor", "qf1", "qf2", "vf", "vf_target"]
V1_LOSSES = {"alpha", "entropy", "policy_loss", "qf_values", "value_loss", "vf_loss", "vf_values"}


def _trainer(
    logdir: Path, make_env: Callable[[int, int], VectorEnv] = make_pendulum, **kw: Any
) -> Any:
    return fast_trainer("sac", make_env, logdir, **kw)


def _batch() -> dict[str, torch.Tensor]:
    return {
        "obs": torch.tensor(
            [[0.1, -0.2, 0.3], [1.0, 0.0, -1.0], [-0.5, 0.5, 0.2], [0.0, 0.9, 0.0]]
        ),
        "actions": torch.tensor([[0.5], [-0.9], [0.0], [0.3]]),
        "rewards": torch.tensor([1.0, -2.0, 0.5, 3.0]),
        "next_obs": torch.tensor(
            [[0.2, -0.1, 0.0], [0.8, 0.1, -0.7], [-0.4, 0.6, 0.1], [0.1, 0.7, -0.2]]
        ),
        "terminated": torch.tensor([0.0, 1.0, 0.0, 1.0]),
    }


def _explicit(
    nets: dict[str, Any], batch: dict[str, torch.Tensor], gen: torch.Generator, alpha: float
) -> dict[str, torch.Tensor]:
    """The v1 targets and losses by hand: the actor's heads, a tanh-squashed Normal, the
    networks' layers called directly (reward_scale 3, gamma 0.9)."""
    actor = nets["actor"]
    obs = batch["obs"]
    with torch.no_grad():
        h = actor.trunk(obs)
        mean = actor.mean(h)
        log_std = -5.0 + 3.5 * (torch.tanh(actor.log_std(h)) + 1.0)
        u = mean + log_std.exp() * torch.randn(mean.shape, generator=gen)
        a = torch.tanh(u)
        normal = torch.distributions.Normal(mean, log_std.exp())
        logp = (normal.log_prob(u) - torch.log(1.0 - a**2)).sum(-1)
        q_new = torch.minimum(
            nets["qf1"].q(torch.cat([obs, a], -1)), nets["qf2"].q(torch.cat([obs, a], -1))
        ).squeeze(-1)
        v_target = q_new - alpha * logp
        v_next = nets["vf_target"].v(batch["next_obs"]).squeeze(-1)
        q_target = 3.0 * batch["rewards"] + 0.9 * (1.0 - batch["terminated"]) * v_next
        v = nets["vf"].v(obs).squeeze(-1)
        sa = torch.cat([obs, batch["actions"]], -1)
        q1, q2 = nets["qf1"].q(sa).squeeze(-1), nets["qf2"].q(sa).squeeze(-1)
    return {
        "v_target": v_target,
        "q_target": q_target,
        "vf_loss": ((v - v_target) ** 2).mean(),
        "value_loss": (((q1 - q_target) ** 2).mean() + ((q2 - q_target) ** 2).mean()) / 2,
        "vf_values": v.mean(),
        "qf_values": q1.mean(),
    }


def test_v1_targets_and_losses_match_explicit_torch(tmp_path: Path) -> None:
    trainer = _trainer(tmp_path, **V1, alpha=0.5, reward_scale=3.0, gamma=0.9, tau=0.25)
    assert sorted(trainer.modules()) == V1_MODULES
    assert not hasattr(trainer, "qf1_target")
    batch = _batch()
    with torch.no_grad():  # V' != V, so that the test tells them apart
        for param in trainer.vf_target.parameters():
            param.add_(0.1 * torch.randn(param.shape, generator=torch.Generator().manual_seed(0)))
    nets = copy.deepcopy(trainer.modules())
    start = trainer.gens.actions.get_state()
    expected = _explicit(nets, batch, torch.Generator().set_state(start), alpha=0.5)

    v_target, q_target = trainer.v1_targets(batch)
    assert not v_target.requires_grad and not q_target.requires_grad
    torch.testing.assert_close(v_target, expected["v_target"], rtol=1e-5, atol=1e-5)
    torch.testing.assert_close(q_target, expected["q_target"], rtol=0, atol=1e-6)
    # terminated rows: the Q target is the scaled reward alone
    torch.testing.assert_close(q_target[[1, 3]], torch.tensor([-6.0, 9.0]))

    trainer.gens.actions.set_state(start)  # update draws the same fresh sample first
    metrics = trainer.update(batch)
    assert {k.removeprefix("losses/") for k in metrics} == V1_LOSSES
    for name in ("vf_loss", "value_loss", "vf_values", "qf_values"):
        torch.testing.assert_close(metrics[f"losses/{name}"], expected[name], rtol=1e-5, atol=1e-6)
    # V' moved by tau towards the updated V; the Q nets have no targets
    for target, old, new in zip(
        trainer.vf_target.parameters(),
        nets["vf_target"].parameters(),
        trainer.vf.parameters(),
        strict=True,
    ):
        torch.testing.assert_close(target, 0.75 * old + 0.25 * new, rtol=1e-6, atol=1e-7)
    assert not torch.equal(trainer.vf.v[0].weight, nets["vf"].v[0].weight)
    trainer.close()


def test_v1_value_lr_defaults_to_q_lr(tmp_path: Path) -> None:
    trainer = _trainer(tmp_path, **V1, q_lr=2e-3)
    assert trainer.vf_optimizer.param_groups[0]["lr"] == 2e-3
    trainer.close()
    trainer = _trainer(tmp_path, **V1, value_lr=5e-4)
    assert trainer.vf_optimizer.param_groups[0]["lr"] == 5e-4
    trainer.close()


def test_v1_training_is_deterministic_and_logs_the_v_losses(tmp_path: Path) -> None:
    def run(logdir: Path, seed: int) -> str:
        algo = AlgorithmSpec.model_validate(fast_config("sac", **V1))
        return train(algo, make_pendulum, seed=seed, logdir=logdir).metrics.read_text()

    a, b, c = run(tmp_path / "a", 5), run(tmp_path / "b", 5), run(tmp_path / "c", 6)
    assert a == b and a != c
    lines = [json.loads(line) for line in a.splitlines()]
    assert lines and all(
        {k.removeprefix("losses/") for k in line if k.startswith("losses/")} == V1_LOSSES
        for line in lines
    )


def test_v1_checkpoint_round_trip_freeze_and_resume(tmp_path: Path) -> None:
    trainer = _trainer(tmp_path / "a", **V1, total_timesteps=256)
    result = trainer.train()
    obs = np.random.default_rng(0).uniform(-1, 1, size=(7, 3)).astype(np.float32)
    expected = trainer.env_action(obs)
    frozen = trainer.freeze()
    trainer.close()
    saved = load_checkpoint(result.checkpoint)
    assert sorted(saved["modules"]) == V1_MODULES
    np.testing.assert_array_equal(load_policy(result.checkpoint).act(obs), expected)
    np.testing.assert_array_equal(frozen.act(obs), expected)

    again = _trainer(tmp_path / "b", **V1)
    again.load_initial(result.checkpoint)
    for name, module in again.modules().items():
        for key, value in module.state_dict().items():
            torch.testing.assert_close(value, saved["modules"][name][key], rtol=0, atol=0)
    again.close()
    resumed = train(
        AlgorithmSpec.model_validate(fast_config("sac", **V1)),
        make_pendulum,
        seed=1,
        logdir=tmp_path / "c",
        init_from=result.checkpoint,
    )
    assert sorted(load_checkpoint(resumed.checkpoint)["modules"]) == V1_MODULES


def test_init_from_the_other_sac_variant_starts_targets_from_the_loaded_nets(
    tmp_path: Path,
) -> None:
    v1 = _trainer(tmp_path / "a", **V1, total_timesteps=256)
    checkpoint = v1.train().checkpoint
    v1.close()
    v2 = _trainer(tmp_path / "b")
    v2.load_initial(checkpoint)
    for target, online in (("qf1_target", "qf1"), ("qf2_target", "qf2")):
        state = v2.modules()[target].state_dict()
        for key, value in v2.modules()[online].state_dict().items():
            torch.testing.assert_close(state[key], value, rtol=0, atol=0)
    v2.close()


@pytest.mark.slow
def test_sac_v1_learns_pendulum(tmp_path: Path) -> None:
    """About 15 s: from about -1,250 (random actions) to better than -600 in 3,500 steps."""
    net = {"hidden": [64, 64], "activation": "relu"}
    config = {
        "kind": "sac",
        **V1,
        "total_timesteps": 3_500,
        "learning_starts": 500,
        "batch_size": 128,
        "policy_frequency": 1,
        "log_every": 500,
        "actor": net,
        "critic": net,
    }
    result = train(AlgorithmSpec.model_validate(config), make_pendulum, seed=0, logdir=tmp_path)
    lines = [json.loads(line) for line in result.metrics.read_text().splitlines()]
    returns = [
        (d["step"], d["charts/episodic_return"]) for d in lines if "charts/episodic_return" in d
    ]
    first = np.mean([r for step, r in returns if step <= 1_000])
    last = np.mean([r for step, r in returns if step > 3_000])
    assert last > first + 500, returns
    assert last > -600, returns
