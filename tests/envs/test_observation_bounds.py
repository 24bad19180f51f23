"""The observation space declares the real bounds of every element, and observations keep them.

gymnasium's checker passes without a warning on the env of every committed spec, and a rollout
with random actions (resets included) never leaves the declared box, noise included.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from uavspec.envs.factory import make_env, make_vec_env
from uavspec.sensors._pipeline import NOISE_SIGMAS
from uavspec.spec.loader import load_spec, load_spec_data


def is_game(path: Path) -> bool:
    """A spec of several agents or with outcomes (the multi-agent game's), or a fleet game's
    (no scenario): not a gymnasium env."""
    data = load_spec_data(path)[0]
    return "scenario" not in data or "outcomes" in data or len(data["scenario"]["agents"]) > 1


ROOT = Path(__file__).resolve().parents[2]
SPECS = sorted(p for p in (ROOT / "specs").rglob("*.yaml") if not is_game(p))
IDS = [str(p.relative_to(ROOT / "specs")) for p in SPECS]


@pytest.mark.parametrize("path", SPECS, ids=IDS)
def test_gymnasium_env_checker_passes_without_warnings(path: Path) -> None:
    env = make_env(load_spec(path), seed=0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    assert [str(w.message) for w in caught] == []
    space = env.observation_space
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))


def _rollout_within_bounds(spec_path: Path, overrides: dict[str, object], steps: int) -> int:
    """Steps a 4-env vector env with seeded random actions; returns the episodes finished."""
    venv = make_vec_env(load_spec(spec_path, overrides), 4, seed=3)
    low, high = venv.single_observation_space.low, venv.single_observation_space.high
    obs, _ = venv.reset(seed=3)
    rng = np.random.default_rng(3)
    finished = 0
    for _ in range(steps):
        assert np.all((low <= obs) & (obs <= high)), np.argwhere((obs < low) | (obs > high))
        action = rng.uniform(-1, 1, venv.action_space.shape).astype(np.float32)
        obs, _, terminated, truncated, _ = venv.step(action)
        finished += int(np.sum(terminated | truncated))
    venv.close()
    return finished


@pytest.mark.parametrize(
    "name",
    ["quickstart.yaml", "point_mass.yaml", "sujecki2026/trees.yaml", "bench/point_mass.yaml"],
)
def test_random_rollouts_stay_within_the_declared_bounds(name: str) -> None:
    finished = _rollout_within_bounds(ROOT / "specs" / name, {}, 300)
    assert finished > 0  # resets happened during the rollout


def test_noisy_sensors_widen_the_bounds_and_stay_within_them() -> None:
    path = ROOT / "specs" / "quickstart.yaml"
    noise = {"sensors.0.noise_std": 0.2}
    clean, env = make_env(load_spec(path), seed=0), make_env(load_spec(path, noise), seed=0)
    first = str(load_spec(path).sensors[0].kind)  # type: ignore[attr-defined]
    noisy = np.zeros(env.observation_space.shape, dtype=bool)
    for name, where in env.observation_layout:
        noisy[where] = name.startswith(f"{first}.")
    widen = NOISE_SIGMAS * 0.2
    space, before = env.observation_space, clean.observation_space
    np.testing.assert_allclose(
        space.low, np.where(noisy, before.low - widen, before.low), atol=1e-6
    )
    np.testing.assert_allclose(
        space.high, np.where(noisy, before.high + widen, before.high), atol=1e-6
    )
    _rollout_within_bounds(path, {**noise, "sensors.0.dropout": 0.1}, 200)
