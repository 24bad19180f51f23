"""REINFORCE specifics: the unclamped action's log-probability, the learned (paper) std, the
gradient-noise metrics."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
from algo_envs import make_pendulum
from algo_fast_configs import fast_config
from gymnasium.vector import VectorEnv, VectorWrapper

from uavspec.algos import algorithm_config, train
from uavspec.algos.common.distributions import gaussian_log_prob
from uavspec.algos.common.gradients import mean_gradient_variance, per_group_gradients
from uavspec.algos.common.policy import to_env_action
from uavspec.algos.reinforce.trainer import Trainer
from uavspec.spec.models import AlgorithmSpec


class RecordActions(VectorWrapper):
    """Keeps every action the env was stepped with."""

    def __init__(self, env: VectorEnv) -> None:
        super().__init__(env)
        self.actions: list[np.ndarray] = []

    def step(self, actions: Any) -> Any:
        self.actions.append(np.array(actions, copy=True))
        return self.env.step(actions)


def _trainer(tmp_path: Path, **overrides: Any) -> Trainer:
    config = algorithm_config(AlgorithmSpec.model_validate(fast_config("reinforce", **overrides)))
    return Trainer(
        config,
        lambda n, seed: RecordActions(make_pendulum(n, seed)),
        seed=3,
        logdir=tmp_path,
        total_timesteps=None,
        device="cpu",
        eval_every=None,
        on_eval=None,
        progress=False,
    )


def test_the_buffer_keeps_the_raw_gaussian_sample_and_the_env_gets_it_clamped(
    tmp_path: Path,
) -> None:
    trainer = _trainer(tmp_path, std=2.0, std_schedule="fixed", max_steps=20)
    obs, _ = trainer.env.reset(seed=3)
    trainer.obs = trainer.observe(obs)
    trainer.actor.log_std.fill_(math.log(2.0))
    replay = torch.Generator().manual_seed(0)
    replay.set_state(trainer.gens.actions.get_state())
    steps = trainer.rollout()
    raw = trainer.act_buf[:steps]
    with torch.no_grad():
        mean, log_std = trainer.actor(torch.as_tensor(trainer.obs_buf[:steps]))
        noise = torch.stack([torch.randn(mean.shape[1:], generator=replay) for _ in raw])
        expected = (mean + log_std.exp() * noise).numpy()
    np.testing.assert_allclose(raw, expected, rtol=0, atol=1e-6)
    outside = np.abs(raw) > 1.0
    assert outside.mean() > 0.3  # std 2: most samples leave [-1, 1]
    # the log-probability the update uses is the density of the raw sample, not of the clamp
    logp = gaussian_log_prob(torch.as_tensor(raw), mean, log_std).numpy()
    clamped = gaussian_log_prob(torch.as_tensor(np.clip(raw, -1, 1)), mean, log_std).numpy()
    density = (
        -0.5 * ((raw - mean.numpy()) / 2.0) ** 2 - math.log(2.0) - 0.5 * math.log(2 * math.pi)
    ).sum(-1)
    np.testing.assert_allclose(logp, density, rtol=1e-5)
    assert not np.allclose(logp, clamped)
    env = trainer.env
    assert isinstance(env, RecordActions)
    sent = np.stack(env.actions[:steps])
    low, high = trainer.action_low, trainer.action_high
    np.testing.assert_allclose(sent, to_env_action(np.clip(raw, -1, 1), low, high), atol=1e-6)
    assert sent.min() >= low.min() and sent.max() <= high.max()
    trainer.close()


def test_a_learned_std_moves_and_restarts_at_the_stage_std(tmp_path: Path) -> None:
    algo = AlgorithmSpec.model_validate(
        fast_config("reinforce", std=0.4, std_schedule="learned", learning_rate=0.01)
    )
    first = train(algo, make_pendulum, seed=0, logdir=tmp_path / "a")
    lines = [json.loads(x) for x in first.metrics.read_text().splitlines()]
    stds = [x["losses/std"] for x in lines if "losses/std" in x]
    assert abs(stds[0] - 0.4) < 0.02 and abs(stds[-1] - 0.4) > 1e-3  # it is learned
    payload = torch.load(first.checkpoint, weights_only=False)
    assert payload["actor_spec"]["learn_std"] is True
    carried = payload["modules"]["actor"]["log_std"]
    assert not torch.allclose(carried, torch.full_like(carried, math.log(0.4)))
    trainer = _trainer(tmp_path / "b", std=0.25, std_schedule="learned")
    trainer.load_initial(first.checkpoint)
    np.testing.assert_allclose(trainer.actor.log_std.detach().exp().numpy(), 0.25, rtol=1e-6)
    assert isinstance(trainer.actor.log_std, torch.nn.Parameter)
    trainer.close()


@pytest.mark.parametrize("baseline", ["none", "mean", "value"])
def test_every_update_logs_a_finite_gradient_norm_and_variance(
    baseline: str, tmp_path: Path
) -> None:
    algo = AlgorithmSpec.model_validate(fast_config("reinforce", baseline=baseline))
    result = train(algo, make_pendulum, seed=1, logdir=tmp_path)
    lines = [json.loads(x) for x in result.metrics.read_text().splitlines()]
    updates = [x for x in lines if "losses/policy_loss" in x]
    assert len(updates) >= 2
    for line in updates:
        for key in ("losses/grad_norm", "losses/grad_variance", "losses/grad_snr"):
            assert math.isfinite(line[key]) and line[key] >= 0, (key, line)
    assert any(x["losses/grad_variance"] > 0 for x in updates)
    events = next(tmp_path.glob("events.out.tfevents.*")).read_bytes()
    assert b"losses/grad_variance" in events and b"losses/grad_norm" in events


def test_the_gradient_statistics_can_be_turned_off(tmp_path: Path) -> None:
    algo = AlgorithmSpec.model_validate(fast_config("reinforce", log_grad_variance=False))
    lines = train(algo, make_pendulum, seed=1, logdir=tmp_path).metrics.read_text()
    assert "losses/grad_variance" not in lines and "losses/grad_norm" in lines


def test_mean_gradient_variance_known_answer() -> None:
    variance, snr = mean_gradient_variance(torch.tensor([[1.0, 0.0], [3.0, 0.0]]))
    assert variance == pytest.approx(1.0)  # sample variance 2 over N = 2
    assert snr == pytest.approx(4.0)  # |(2, 0)|^2 / 1
    variance, snr = mean_gradient_variance(torch.tensor([[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]]))
    assert variance == 0.0 and snr == math.inf
    with pytest.raises(ValueError, match="n must be >= 2"):
        mean_gradient_variance(torch.zeros(1, 3))


def test_per_group_gradients_average_to_the_batch_gradient() -> None:
    gen = torch.Generator().manual_seed(0)
    w = torch.randn(3, generator=gen, requires_grad=True)
    x = torch.randn(10, 3, generator=gen)
    groups = torch.tensor([0, 0, 1, 1, 1, 2, 2, 2, 2, 0])
    terms = torch.tanh(x @ w) ** 2
    h = per_group_gradients(terms * (3 / terms.shape[0]), groups, 3, [w])
    (batch,) = torch.autograd.grad(terms.mean(), [w], retain_graph=True)
    torch.testing.assert_close(h.mean(0), batch)
    (first,) = torch.autograd.grad(terms[groups == 0].sum(), [w])
    torch.testing.assert_close(h[0], first * 3 / 10)
