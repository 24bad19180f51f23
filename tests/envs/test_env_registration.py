"""``gymnasium.make_vec`` reaches the natively batched env through the vector entry point."""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import uavspec
from uavspec.envs.vector import UavVectorEnv

SPEC = "specs/quickstart.yaml"


def _rollout(env: gymnasium.vector.VectorEnv, seed: int, steps: int) -> dict[str, np.ndarray]:
    """Observations, rewards and end flags of ``steps`` seeded random steps (autoreset on)."""
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out: dict[str, list[Any]] = {"obs": [obs], "reward": [], "terminated": [], "truncated": []}
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, env.action_space.shape))
        for key, value in zip(out, (obs, reward, terminated, truncated), strict=True):
            out[key].append(value)
    return {key: np.array(values) for key, values in out.items()}


def test_make_vec_with_the_vector_entry_point_is_the_native_env() -> None:
    env = gymnasium.make_vec(
        uavspec.ENV_ID, num_envs=6, vectorization_mode="vector_entry_point", spec=SPEC
    )
    assert isinstance(env, UavVectorEnv)
    assert env.num_envs == 6 and env.action_space.shape == (6, 4)
    assert env.unwrapped.spec is not None and env.unwrapped.spec.id == uavspec.ENV_ID
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


def test_make_vec_gives_the_trajectories_of_make_vec_env() -> None:
    made = gymnasium.make_vec(
        uavspec.ENV_ID, num_envs=8, vectorization_mode="vector_entry_point", spec=SPEC, seed=5
    )
    native = uavspec.make_vec_env(SPEC, 8, seed=5)
    got, want = _rollout(made, 11, 250), _rollout(native, 11, 250)  # 250 steps: episodes end
    assert want["terminated"].any() or want["truncated"].any()
    for key in want:
        np.testing.assert_array_equal(got[key], want[key])


def test_make_vec_passes_the_factory_options() -> None:
    env = gymnasium.make_vec(
        uavspec.ENV_ID,
        num_envs=2,
        vectorization_mode="vector_entry_point",
        spec=SPEC,
        stage="near",
        autoreset_mode="SameStep",
    )
    assert isinstance(env, UavVectorEnv)
    assert env.autoreset_mode == AutoresetMode.SAME_STEP
    near = uavspec.make_vec_env(SPEC, 2, stage="near")
    assert env.uav_spec == near.uav_spec


@pytest.mark.parametrize(("mode", "kind"), [(None, UavVectorEnv), ("sync", SyncVectorEnv)])
def test_make_vec_defaults_to_the_native_env_and_still_syncs(mode: str | None, kind: type) -> None:
    env = gymnasium.make_vec(uavspec.ENV_ID, num_envs=2, vectorization_mode=mode, spec=SPEC)
    assert isinstance(env, kind)
    env.close()
