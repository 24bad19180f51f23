"""Seeded learning tests on Pendulum-v1 (random policy: about -1,200 per episode)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from algo_envs import make_pendulum

from uavspec.algos import train
from uavspec.spec.models import AlgorithmSpec

NET_128 = {"hidden": [128, 128], "activation": "relu"}


def _returns(metrics: Path) -> list[tuple[int, float]]:
    lines = [json.loads(line) for line in metrics.read_text().splitlines()]
    return [
        (d["step"], d["charts/episodic_return"]) for d in lines if "charts/episodic_return" in d
    ]


def _train(config: dict[str, Any], tmp_path: Path) -> list[tuple[int, float]]:
    result = train(AlgorithmSpec.model_validate(config), make_pendulum, seed=0, logdir=tmp_path)
    return _returns(result.metrics)


@pytest.mark.slow
def test_sac_beats_minus_400_within_8k_steps(tmp_path: Path) -> None:
    config = {
        "kind": "sac",
        "total_timesteps": 8_000,
        "learning_starts": 2_000,
        "actor": NET_128,
        "critic": NET_128,
    }
    returns = _train(config, tmp_path)
    last = [r for step, r in returns if step > 6_000]  # the last 10 episodes
    assert np.mean(last) > -400, returns


@pytest.mark.slow
def test_ddpg_improves(tmp_path: Path) -> None:
    config = {
        "kind": "ddpg",
        "total_timesteps": 10_000,
        "learning_starts": 2_000,
        "actor": NET_128,
        "critic": NET_128,
    }
    returns = _train(config, tmp_path)
    first = np.mean([r for step, r in returns if step <= 2_000])  # random actions
    last = np.mean([r for step, r in returns if step > 8_000])
    assert last > first + 500, returns
    assert last > -400, returns


@pytest.mark.slow
def test_ppo_improves(tmp_path: Path) -> None:
    config = {
        "kind": "ppo",
        "total_timesteps": 100_000,
        "num_envs": 4,
        "num_steps": 1024,
        "num_minibatches": 16,
        "update_epochs": 10,
        "gamma": 0.9,
        "learning_rate": 1e-3,
    }
    returns = _train(config, tmp_path)
    first = np.mean([r for _, r in returns[:2]])
    last = np.mean([r for _, r in returns[-3:]])
    assert last > first + 500, returns
    assert last > -500, returns
