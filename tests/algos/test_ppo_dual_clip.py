"""Dual-clip PPO (Song et al. 2023's clip2, Ye et al. 2020) and the update statistics it is
compared by: the bound's fraction, the sampling diversity k and the policy loss variance."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch
from algo_envs import make_pendulum
from algo_fast_configs import fast_config, fast_trainer

from uavspec.algos import train
from uavspec.algos.common.losses import dual_clip_active, ppo_policy_loss, unordinary_samples
from uavspec.spec.models import AlgorithmSpec

RATIO = torch.tensor([0.5, 1.0, 1.5, 3.0, 0.5, 3.0, 1.1, 5.0])
ADV = torch.tensor([1.0, 1.0, 1.0, -1.0, -1.0, 2.0, -2.0, -0.5])


def test_dual_clip_loss_is_song_et_al_eq_5() -> None:
    """-mean(where(A<0, max(min(rA, clip(r)A), τA), min(rA, clip(r)A))) on a hand batch:
    the per-sample objective is [.5, 1, 1.2, -2, -.8, 2.4, -2.2, -1] with τ = 2."""
    loss = ppo_policy_loss(RATIO, ADV, clip_coef=0.2, dual_clip=2.0).mean()
    torch.testing.assert_close(loss, torch.tensor(-(0.5 + 1 + 1.2 - 2 - 0.8 + 2.4 - 2.2 - 1) / 8))
    g = torch.Generator().manual_seed(0)
    r = torch.rand(1000, generator=g) * 6
    a = torch.randn(1000, generator=g)
    surrogate = torch.minimum(r * a, torch.clamp(r, 0.8, 1.2) * a)
    expected = -torch.where(a < 0, torch.maximum(surrogate, 3.0 * a), surrogate)
    torch.testing.assert_close(ppo_policy_loss(r, a, 0.2, 3.0), expected, rtol=0, atol=0)


def test_dual_clip_fraction_by_hand() -> None:
    # A < 0 and r > τ = 2: samples 3 (r 3, A -1) and 7 (r 5, A -0.5); 6 (r 1.1) stays below
    active = dual_clip_active(RATIO, ADV, 2.0)
    assert active.tolist() == [False, False, False, True, False, False, False, True]
    assert not dual_clip_active(RATIO, ADV, None).any()
    # exactly where the bound changes the clipped loss
    changed = ppo_policy_loss(RATIO, ADV, 0.2, 2.0) != ppo_policy_loss(RATIO, ADV, 0.2, None)
    assert torch.equal(changed, active)


def test_unordinary_samples_by_hand() -> None:
    # A < 0 and r outside (0.8, 1.2): samples 3 (r 3), 4 (r 0.5), 7 (r 5); 6 (r 1.1) is inside,
    # 0 (r 0.5) and 5 (r 3) have A > 0: k = 3/8
    unordinary = unordinary_samples(RATIO, ADV, 0.2)
    assert unordinary.tolist() == [False, False, False, True, True, False, False, True]
    assert float(unordinary.float().mean()) == 3 / 8
    edges = unordinary_samples(torch.tensor([0.8, 1.2, 0.81]), -torch.ones(3), 0.2)
    assert edges.tolist() == [True, True, False]  # the open interval: its ends are outside


def _learn_once(tmp_path: Path, **overrides: object) -> tuple[dict[str, float], object]:
    trainer = fast_trainer("ppo", make_pendulum, tmp_path, **overrides)
    obs, _ = trainer.env.reset(seed=trainer.seed)
    trainer.obs = trainer.observe(obs)
    while not trainer.ready():
        trainer.record(*trainer.step_env(trainer.act(trainer.obs)))
    return trainer.learn(), trainer


def test_one_epoch_of_one_minibatch_has_ratio_one_so_k_and_the_fractions_are_zero(
    tmp_path: Path,
) -> None:
    """The only minibatch of a one-epoch update sees the rollout policy itself (r = 1)."""
    metrics, trainer = _learn_once(
        tmp_path, update_epochs=1, num_minibatches=1, dual_clip=1.01, learning_rate=0.1
    )
    assert metrics["losses/unordinary_fraction"] == 0.0
    assert metrics["losses/dual_clip_fraction"] == 0.0
    assert metrics["losses/policy_loss_var"] == 0.0  # one minibatch
    assert trainer.last_diversity == 0.0  # type: ignore[attr-defined]


def test_k_is_the_last_epochs_share_and_the_bound_acts_once_ratios_move(tmp_path: Path) -> None:
    """A large learning rate moves the ratios: later epochs see unordinary samples and, with
    τ close to 1, ratios beyond τ on bad actions."""
    fresh = fast_trainer("ppo", make_pendulum, tmp_path / "fresh")
    assert fresh.last_diversity is None  # type: ignore[attr-defined]
    metrics, trainer = _learn_once(
        tmp_path / "moved", update_epochs=4, num_minibatches=2, dual_clip=1.05, learning_rate=0.05
    )
    k = metrics["losses/unordinary_fraction"]
    assert 0.0 < k < 1.0
    assert trainer.last_diversity == k  # type: ignore[attr-defined]
    assert metrics["losses/dual_clip_fraction"] > 0.0
    assert metrics["losses/policy_loss_var"] > 0.0


def test_an_inactive_bound_trains_bit_identically_to_standard_ppo(tmp_path: Path) -> None:
    """τ so large that no ratio reaches it: the same metrics file as dual_clip null."""

    def run(name: str, dual_clip: float | None) -> list[dict[str, float]]:
        algo = AlgorithmSpec.model_validate(fast_config("ppo", dual_clip=dual_clip))
        result = train(algo, make_pendulum, seed=2, logdir=tmp_path / name)
        return [json.loads(line) for line in result.metrics.read_text().splitlines()]

    standard, bounded = run("standard", None), run("bounded", 1e9)
    assert standard == bounded
    assert all(line["losses/dual_clip_fraction"] == 0.0 for line in standard)
    assert np.all(np.isfinite([line["losses/policy_loss_var"] for line in standard]))
