"""Learning on the product's own quickstart scenario, within the budgets the spec documents."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import uavspec
from uavspec.algos import load_policy, train
from uavspec.study.evaluate import evaluate

SPEC = "specs/quickstart.yaml"


def _entry(label: str) -> uavspec.Spec:
    spec = uavspec.load_spec(SPEC)
    entries = [a for a in spec.algorithms if a.label == label]
    if not entries:
        pytest.skip(f"{SPEC} declares no {label!r} algorithm")
    return spec


def _train_and_evaluate(label: str, tmp_path: Path) -> tuple[float, float]:
    """(success rate before training, after) over 100 deterministic episodes."""
    spec = _entry(label)
    algo = next(a for a in spec.algorithms if a.label == label)

    def make(n: int, seed: int) -> uavspec.envs.vector.UavVectorEnv:
        return uavspec.make_vec_env(spec, n, seed=seed, autoreset_mode=AutoresetMode.SAME_STEP)

    before = evaluate(uavspec.make_vec_env(spec, 50, seed=99), lambda o: np.zeros((len(o), 4)), 100)
    result = train(algo, make, seed=0, logdir=tmp_path / label)
    policy = load_policy(result.checkpoint)
    after = evaluate(
        uavspec.make_vec_env(spec, 50, seed=99), lambda o: policy.act(o, deterministic=True), 100
    )
    return before.success_rate, after.success_rate


@pytest.mark.slow
def test_ppo_reaches_80_percent_success_on_quickstart_within_its_budget(tmp_path: Path) -> None:
    _, after = _train_and_evaluate("ppo", tmp_path)
    assert after >= 0.8, f"PPO success rate {after:.2f} < 0.80"


@pytest.mark.slow
def test_reinforce_improves_its_success_rate_on_quickstart(tmp_path: Path) -> None:
    before, after = _train_and_evaluate("reinforce", tmp_path)
    assert after > before + 0.2, f"REINFORCE success {before:.2f} -> {after:.2f}"
