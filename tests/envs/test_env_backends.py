"""A whole ``BatchedSim`` rollout gives the same numbers under both backends (numba, numpy).

The kernels are compared one by one in ``tests/sim/test_fast_paths.py``; here the env itself
runs end to end, partial resets included: the quadrotor with sphere-cast rays among random
trees, and the point mass. Actions are drawn from a seeded generator, the same for both, so
any difference comes from the backends alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from uavspec.envs.core import BatchedSim
from uavspec.sim import _jit
from uavspec.sim.types import OUTCOMES
from uavspec.spec.loader import load_spec

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")

SPECS = Path(__file__).resolve().parents[2] / "specs"


@dataclass
class Rollout:
    observations: np.ndarray  # (T + 1, N, D), after each step's resets
    rewards: np.ndarray  # (T, N)
    terms: dict[str, np.ndarray]  # name -> (T, N)
    terminated: np.ndarray  # (T, N)
    truncated: np.ndarray  # (T, N)
    outcomes: np.ndarray  # (T, N)


def rollout(
    path: Path, backend: str, num_envs: int, steps: int, seed: int, overrides: dict | None = None
) -> Rollout:
    """Steps ``BatchedSim`` with seeded random actions, resetting finished envs each step."""
    spec = load_spec(path, overrides)
    with _jit.use_backend(backend):
        sim = BatchedSim(spec, num_envs, seed)
        rng = np.random.default_rng(seed)
        obs, rewards, terms, terminated, truncated, outcomes = [sim.reset()], [], [], [], [], []
        for _ in range(steps):
            result = sim.step(rng.uniform(-1, 1, (num_envs, sim.action_size)))
            finished = result.terminated | result.truncated
            obs.append(sim.reset(finished) if finished.any() else result.observation)
            rewards.append(result.reward)
            terms.append(result.reward_terms)
            terminated.append(result.terminated)
            truncated.append(result.truncated)
            outcomes.append(result.outcome)
    return Rollout(
        np.array(obs),
        np.array(rewards),
        {k: np.array([t[k] for t in terms]) for k in terms[0]},
        np.array(terminated),
        np.array(truncated),
        np.array(outcomes),
    )


@pytest.mark.parametrize(
    ("name", "num_envs", "steps"),
    [("sujecki2026/trees.yaml", 8, 300), ("point_mass.yaml", 16, 300)],
)
def test_numba_and_numpy_backends_give_the_same_rollout(
    name: str, num_envs: int, steps: int
) -> None:
    fast = rollout(SPECS / name, "numba", num_envs, steps, seed=4)
    ref = rollout(SPECS / name, "numpy", num_envs, steps, seed=4)
    np.testing.assert_allclose(fast.observations, ref.observations, rtol=0, atol=1e-6)
    np.testing.assert_allclose(fast.rewards, ref.rewards, rtol=1e-9, atol=1e-9)
    assert fast.terms.keys() == ref.terms.keys()
    for key in fast.terms:
        np.testing.assert_allclose(fast.terms[key], ref.terms[key], rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(fast.outcomes, ref.outcomes)
    np.testing.assert_array_equal(fast.terminated, ref.terminated)
    np.testing.assert_array_equal(fast.truncated, ref.truncated)
    # the rollout is worth comparing: many episodes, ended in more than one way
    ended = fast.outcomes[fast.outcomes > 0]
    assert ended.size >= num_envs and len(set(ended.tolist())) >= 2, [OUTCOMES[k] for k in ended]


TURNED_BOXES = {  # the trees study with three walls turned about the vertical, one at random
    "scenario.obstacles.fixed": [
        {"kind": "box", "name": "a", "center": [4, 2, 3], "size": [8, 1, 6], "yaw_deg": 35},
        {"kind": "box", "name": "b", "center": [-3, -4, 2], "size": [6, 2, 4], "yaw_deg": -60},
        {"kind": "box", "name": "c", "center": [0, 6, 2], "size": [5, 1, 4],
         "yaw_deg": {"dist": "uniform", "low": -90, "high": 90}},
    ],
}  # fmt: skip


def test_backends_agree_among_turned_boxes() -> None:
    path = SPECS / "sujecki2026/trees.yaml"
    fast = rollout(path, "numba", 8, 200, seed=5, overrides=TURNED_BOXES)
    ref = rollout(path, "numpy", 8, 200, seed=5, overrides=TURNED_BOXES)
    np.testing.assert_allclose(fast.observations, ref.observations, rtol=0, atol=1e-6)
    np.testing.assert_allclose(fast.rewards, ref.rewards, rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(fast.outcomes, ref.outcomes)
    assert (fast.outcomes == OUTCOMES.index("crash_obstacle")).any()  # obstacles are hit


def test_two_sims_with_their_own_backends_step_side_by_side() -> None:
    """Each sim runs its own backend whatever the process-wide one, the same numbers as alone."""
    spec = load_spec(SPECS / "sujecki2026/trees.yaml")
    n, steps = 8, 40
    with _jit.use_backend("numpy"):  # the process-wide choice; the sims' own win
        fast = BatchedSim(spec, n, 4, backend="numba")
        ref = BatchedSim(spec, n, 4, backend="numpy")
        assert fast.dynamics.backend == "numba" and ref.dynamics.backend == "numpy"
        assert _jit.backend() == "numpy"
        rng = np.random.default_rng(4)
        obs = [(fast.reset(), ref.reset())]
        states, rewards = [], []
        for _ in range(steps):
            action = rng.uniform(-1, 1, (n, fast.action_size))
            a, b = fast.step(action), ref.step(action)
            obs.append((a.observation, b.observation))
            states.append((fast.state["position"].copy(), ref.state["position"].copy()))
            rewards.append((a.reward, b.reward))
            assert _jit.backend() == "numpy"
    for x, y in states:
        np.testing.assert_allclose(x, y, rtol=1e-12, atol=1e-12)
    for x, y in rewards:
        np.testing.assert_allclose(x, y, rtol=1e-12, atol=1e-12)
    for x, y in obs:
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-6)  # float32 readings
    alone = rollout(SPECS / "sujecki2026/trees.yaml", "numba", n, steps, seed=4)
    np.testing.assert_array_equal(np.array([o[0] for o in obs]), alone.observations)
