"""Carried observation statistics (init_from) adapt to the next task instead of saturating."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from algo_envs import make_pendulum
from algo_fast_configs import fast_config

from uavspec.algos import algorithm_config, train
from uavspec.algos.common.checkpoint import load_checkpoint
from uavspec.algos.common.normalize import ObsNormalizer, RunningMeanStd
from uavspec.algos.ppo.trainer import Trainer
from uavspec.spec.models import AlgorithmSpec


def test_carry_keeps_mean_floors_var_and_caps_count() -> None:
    rms = RunningMeanStd((3,))
    rms.mean = np.array([1.0, -2.0, 0.5])
    rms.var = np.array([4.0, 0.0, 1e-5])
    rms.count = 50_000.0
    rms.carry(10_000, 1e-2)
    np.testing.assert_array_equal(rms.mean, [1.0, -2.0, 0.5])
    np.testing.assert_array_equal(rms.var, [4.0, 1e-2, 1e-2])
    assert rms.count == 10_000.0
    rms.count = 300.0
    rms.carry(10_000, 1e-2)
    assert rms.count == 300.0  # fewer samples than the cap: unchanged


def _saturated_after_switch(carry: bool) -> float:
    """Stage 1: channel 1 constant 0 for 100,000 samples; stage 2: channel 1 ~ N(0, 1).
    Returns the fraction of channel-1 values at the ±10 clip in stage-2 samples 1,600..4,800
    (batches of 16, the stats updated by each batch before it is normalised)."""
    rng = np.random.default_rng(0)
    norm = ObsNormalizer(2, clip=10.0)
    for _ in range(100):
        norm(np.stack([rng.normal(size=1000), np.zeros(1000)], axis=1), update=True)
    if carry:
        norm.rms.carry(10_000, 1e-2)
    saturated = []
    for i in range(300):
        z = norm(rng.normal(size=(16, 2)), update=True)
        if i >= 100:
            saturated.append(np.abs(z[:, 1]) >= 10.0)
    return float(np.mean(saturated))


def test_constant_channel_stops_saturating_after_carry() -> None:
    assert _saturated_after_switch(carry=True) < 0.002
    assert _saturated_after_switch(carry=False) > 0.05  # uncapped: still saturating


def test_init_from_caps_carried_count_and_floors_var(tmp_path: Path) -> None:
    first = train(
        AlgorithmSpec.model_validate(fast_config("ppo")), make_pendulum, seed=1, logdir=tmp_path
    )
    saved = load_checkpoint(first.checkpoint)["obs_normalizer"]
    assert saved["count"] > 300
    config = algorithm_config(
        AlgorithmSpec.model_validate(
            fast_config("ppo", obs_norm_carry_count=300, obs_norm_carry_var_floor=0.5)
        )
    )
    trainer = Trainer(
        config,
        make_pendulum,
        seed=3,
        logdir=tmp_path / "b",
        total_timesteps=None,
        device="cpu",
        eval_every=None,
        on_eval=None,
        progress=False,
    )
    trainer.load_initial(first.checkpoint)
    rms = trainer.normalizer.rms  # type: ignore[union-attr]
    np.testing.assert_array_equal(rms.mean, saved["mean"])
    np.testing.assert_array_equal(rms.var, np.maximum(saved["var"], 0.5))
    assert rms.count == 300.0
    trainer.close()
