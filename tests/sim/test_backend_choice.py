"""A backend chosen per instance: the model's own choice wins, ``None`` follows the process."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from uavspec.sim import _jit
from uavspec.sim.dynamics.point_mass import PointMass, PointMassConfig
from uavspec.sim.dynamics.quadrotor import Quadrotor, QuadrotorConfig

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")


def _inputs(model: Quadrotor, n: int = 16) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    rng = np.random.default_rng(2)
    state = model.initial_state(rng.uniform(-5, 5, (n, 3)), rng.uniform(-3, 3, n))
    state["velocity"] = rng.normal(0, 2, (n, 3))
    return state, rng.uniform(-1, 1, (n, 4)), rng.normal(0, 2, (4, n, 3))


def test_without_a_choice_a_model_follows_the_process_wide_backend() -> None:
    model = Quadrotor(QuadrotorConfig())
    assert model.chosen_backend is None
    for name in _jit.BACKENDS:
        with _jit.use_backend(name):
            assert model.backend == name


@pytest.mark.parametrize("chosen", _jit.BACKENDS)
def test_a_models_own_backend_wins_over_the_process_wide_one(chosen: str) -> None:
    config = QuadrotorConfig(control="velocity")
    own = Quadrotor(config, backend=chosen)  # type: ignore[arg-type]
    state, action, winds = _inputs(own)
    with _jit.use_backend(chosen):
        want, want_path = Quadrotor(config).step_path(state, action, winds, 0.02)
    other = "numpy" if chosen == "numba" else "numba"
    with _jit.use_backend(other):
        assert own.backend == chosen
        got, got_path = own.step_path(state, action, winds, 0.02)
        single = own.step(state, action, winds[0], 0.02)

    # The compiled kernel is exact; numpy's SIMD loops can round a last bit differently from
    # one call to the next (they depend on the arrays' alignment), so the reference is held
    # to a few ulps of each array's scale (values near 0 included); the other backend differs
    # by ~1e-13 relative and fails it.
    def few_ulps(a: np.ndarray, b: np.ndarray, err_msg: str = "") -> None:
        scale = float(np.max(np.abs(b))) if np.size(b) else 0.0
        atol = 8 * np.finfo(np.float64).eps * scale
        np.testing.assert_allclose(a, b, rtol=4e-15, atol=atol, err_msg=err_msg)

    same = np.testing.assert_array_equal if chosen == "numba" else few_ulps
    same(got_path, want_path)
    for key in want:
        same(got[key], want[key], err_msg=key)
    with _jit.use_backend(chosen):
        same(single["position"], Quadrotor(config).step(state, action, winds[0], 0.02)["position"])


def test_two_models_with_different_backends_agree_side_by_side() -> None:
    config = QuadrotorConfig(control="attitude")
    fast, ref = Quadrotor(config, backend="numba"), Quadrotor(config, backend="numpy")
    a = b = _inputs(fast)[0]
    rng = np.random.default_rng(9)
    for _ in range(10):
        action, wind = rng.uniform(-1, 1, (16, 4)), rng.normal(0, 2, (16, 3))
        a, b = fast.step(a, action, wind, 0.02), ref.step(b, action, wind, 0.02)
    for key in a:
        np.testing.assert_allclose(a[key], b[key], rtol=1e-12, atol=1e-12, err_msg=key)


def test_every_model_takes_a_backend_and_names_are_checked() -> None:
    assert PointMass(PointMassConfig(), backend="numpy").backend == "numpy"
    with pytest.raises(ValueError, match="backend must be one of"):
        Quadrotor(QuadrotorConfig(), backend="cuda")  # type: ignore[arg-type]


def test_a_backend_scope_holds_for_its_thread_only() -> None:
    seen: dict[str, str] = {}
    inside, release = threading.Event(), threading.Event()

    def other_thread() -> None:
        inside.wait()
        seen["other"] = _jit.backend()
        release.set()

    with _jit.use_backend("numba"):
        worker = threading.Thread(target=other_thread)
        worker.start()
        with _jit.backend_scope("numpy"):
            seen["scoped"] = _jit.backend()
            inside.set()
            release.wait()
        worker.join()
        seen["after"] = _jit.backend()
        with _jit.backend_scope(None):
            seen["none"] = _jit.backend()
    assert seen == {"scoped": "numpy", "other": "numba", "after": "numba", "none": "numba"}
