"""Real outside clients use uavspec envs as they are: Stable-Baselines3 and gymnasium's tools."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import uavspec

sb3 = pytest.importorskip("stable_baselines3")

ROOT = Path(__file__).resolve().parents[2]


def _ppo(seed: int) -> tuple[object, np.ndarray]:
    """SB3 PPO trained 512 steps on the quickstart env; its actions on 16 fixed observations."""
    env = uavspec.make_env(ROOT / "specs" / "quickstart.yaml", seed=0)
    model = sb3.PPO(
        "MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=2, seed=seed, device="cpu"
    )
    model.learn(total_timesteps=512)
    probe = uavspec.make_vec_env(ROOT / "specs" / "quickstart.yaml", 16, seed=7)
    obs, _ = probe.reset(seed=7)
    actions, _ = model.predict(obs, deterministic=True)
    return model, actions


@pytest.mark.parametrize("name", ["quickstart.yaml", "sujecki2026/trees.yaml"])
def test_stable_baselines3_env_checker_passes_without_warnings(name: str) -> None:
    from stable_baselines3.common.env_checker import check_env

    env = uavspec.make_env(ROOT / "specs" / name, seed=0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []


def test_stable_baselines3_ppo_learns_deterministically_and_round_trips(tmp_path: Path) -> None:
    model, actions = _ppo(seed=0)
    again, same = _ppo(seed=0)
    _, other = _ppo(seed=1)
    assert actions.shape == (16, 4) and np.all(np.abs(actions) <= 1.0)
    np.testing.assert_array_equal(actions, same)  # one seed, one policy, bit for bit
    assert not np.allclose(actions, other)  # and the seed matters
    untrained = sb3.PPO("MlpPolicy", model.get_env(), seed=0, device="cpu")
    params = model.policy.state_dict()
    assert any(
        not np.array_equal(v.numpy(), untrained.policy.state_dict()[k].numpy())
        for k, v in params.items()
    )  # learning moved the weights
    model.save(tmp_path / "ppo.zip")
    loaded = sb3.PPO.load(tmp_path / "ppo.zip", device="cpu")
    probe = uavspec.make_vec_env(ROOT / "specs" / "quickstart.yaml", 16, seed=7)
    obs, _ = probe.reset(seed=7)
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], actions)
    assert again.num_timesteps == model.num_timesteps == 512
