"""Checkpoints: atomic, a round trip gives identical actions, init_from checks shapes."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import torch
from algo_envs import make_pendulum
from algo_fast_configs import ONE_AGENT_KINDS, fast_config, fast_trainer
from gymnasium.vector import VectorEnv

from uavspec.algos import load_policy, train
from uavspec.algos.common.checkpoint import load_checkpoint, save_checkpoint
from uavspec.errors import CompatibilityError
from uavspec.spec.models import AlgorithmSpec


def _trainer(kind: str, make_env: Callable[[int, int], VectorEnv], logdir: Path, **kw: object):  # type: ignore[no-untyped-def]
    return fast_trainer(kind, make_env, logdir, **kw)


@pytest.mark.parametrize("kind", ONE_AGENT_KINDS)
def test_round_trip_gives_identical_actions(kind: str, tmp_path: Path) -> None:
    trainer = _trainer(kind, make_pendulum, tmp_path, total_timesteps=256)
    result = trainer.train()
    obs = np.random.default_rng(0).uniform(-1, 1, size=(7, 3)).astype(np.float32)
    expected = trainer.env_action(obs)
    trainer.close()
    policy = load_policy(result.checkpoint)
    actions = policy.act(obs)
    np.testing.assert_array_equal(actions, expected)
    assert actions.shape == (7, 1) and np.all(np.abs(actions) <= 2.0)
    assert (policy.observation_size, policy.action_size) == (3, 1)
    assert policy.metadata["algorithm"] == kind
    assert policy.metadata["config"]["kind"] == kind
    stochastic = load_policy(result.checkpoint, seed=1).act(obs, deterministic=False)
    again = load_policy(result.checkpoint, seed=1).act(obs, deterministic=False)
    np.testing.assert_array_equal(stochastic, again)


def test_init_from_loads_weights_and_obs_statistics(tmp_path: Path) -> None:
    first = train(
        AlgorithmSpec.model_validate(fast_config("ppo")),
        make_pendulum,
        seed=1,
        logdir=tmp_path / "a",
    )
    trainer = _trainer("ppo", make_pendulum, tmp_path / "b")
    trainer.load_initial(first.checkpoint)
    saved = load_checkpoint(first.checkpoint)
    for name, module in trainer.modules().items():
        for key, value in module.state_dict().items():
            torch.testing.assert_close(value, saved["modules"][name][key], rtol=0, atol=0)
    np.testing.assert_array_equal(trainer.normalizer.rms.mean, saved["obs_normalizer"]["mean"])
    trainer.close()
    resumed = train(
        AlgorithmSpec.model_validate(fast_config("ppo")),
        make_pendulum,
        seed=1,
        logdir=tmp_path / "c",
        init_from=first.checkpoint,
    )
    assert resumed.checkpoint.is_file()


def test_init_from_rejects_other_shapes_and_algorithms(tmp_path: Path) -> None:
    first = train(
        AlgorithmSpec.model_validate(fast_config("ppo", total_timesteps=128)),
        make_pendulum,
        seed=1,
        logdir=tmp_path / "a",
    )

    def mountain_car(n: int, seed: int) -> VectorEnv:  # obs size 2 instead of 3
        return make_pendulum(n, seed, "MountainCarContinuous-v0")

    with pytest.raises(CompatibilityError, match="observation size 3 \\(this env: 2\\)"):
        train(
            AlgorithmSpec.model_validate(fast_config("ppo")),
            mountain_car,
            seed=1,
            logdir=tmp_path / "b",
            init_from=first.checkpoint,
        )
    with pytest.raises(CompatibilityError, match="algorithm 'ppo'"):
        train(
            AlgorithmSpec.model_validate(fast_config("sac")),
            make_pendulum,
            seed=1,
            logdir=tmp_path / "c",
            init_from=first.checkpoint,
        )
    bigger = fast_config("ppo", actor={"hidden": [32], "activation": "tanh"})
    with pytest.raises(CompatibilityError, match="network 'actor'"):
        train(
            AlgorithmSpec.model_validate(bigger),
            make_pendulum,
            seed=1,
            logdir=tmp_path / "d",
            init_from=first.checkpoint,
        )


def test_checkpoint_is_written_atomically(tmp_path: Path) -> None:
    path = save_checkpoint(tmp_path / "x.pt", {"value": torch.ones(2)})
    save_checkpoint(path, {"value": torch.zeros(2)})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.pt"]
    torch.testing.assert_close(load_checkpoint(path)["value"], torch.zeros(2))
