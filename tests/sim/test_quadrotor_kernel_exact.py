"""The vectorised quadrotor kernel gives the bits of the scalar one it replaced.

The oracle is the scalar kernel (one env at a time, :mod:`_scalar_quadrotor_kernel` here); the
kernel under test runs the envs in blocks of ``B`` lanes. Every state entry and the path must
be equal as arrays (``np.array_equal``), not close: for each control mode, batch sizes around
the block size, with and without plant scale, wind per step or per call, on one thread and
split over two.
"""

from __future__ import annotations

import math
from typing import get_args

import numpy as np
import pytest
from _scalar_quadrotor_kernel import quadrotor_step as scalar_step

from uavspec.sim import _jit
from uavspec.sim.dynamics import _quadrotor_kernel as kernel
from uavspec.sim.dynamics.quadrotor import Control, Quadrotor, QuadrotorConfig
from uavspec.sim.types import State

pytestmark = pytest.mark.skipif(not _jit.HAVE_NUMBA, reason="numba is not installed")

MODES: tuple[str, ...] = get_args(Control)
SIZES = (1, kernel.B - 1, kernel.B, kernel.B + 1, 1000)  # 1000 >= PARALLEL_MIN_ENVS
H, N_INNER, DECAY = 0.005, 3, float(np.exp(-0.005 / 0.03))


def random_state(model: Quadrotor, n: int, rng: np.random.Generator, plant_scale: bool) -> State:
    """Tilted, spinning (a quarter of the envs fast enough that a rotation per inner step
    exceeds ``SERIES_MAX_ANGLE``), moving states with full integrators; every seventh env level
    and at rest (a tilt error of zero: the ``sin_angle <= 1e-9`` branch)."""
    state = model.initial_state(rng.uniform(-5, 5, (n, 3)), rng.uniform(-3, 3, n))
    q = rng.normal(size=(n, 4))
    state["quaternion"] = q / np.linalg.norm(q, axis=1, keepdims=True)
    state["velocity"] = rng.normal(0, 3, (n, 3))
    fast = rng.random(n) < 0.25
    state["angular_velocity"] = rng.normal(0, 2, (n, 3)) + fast[:, None] * rng.normal(0, 40, (n, 3))
    state["rotor_speed"] = rng.uniform(200, 1000, (n, 4))
    for key in ("angular_acceleration", "velocity_reference", "velocity_integral"):
        state[key] = rng.normal(0, 2, (n, 3))
    state["rate_integral"] = rng.normal(0, 5, (n, 3))
    level = np.arange(n) % 7 == 3
    state["quaternion"][level] = [1.0, 0.0, 0.0, 0.0]
    for key in ("velocity", "angular_velocity", "angular_acceleration", "velocity_reference"):
        state[key][level] = 0.0
    if plant_scale:
        state[kernel.PLANT_SCALE] = rng.uniform(0.7, 1.3, (n, 2))
    else:
        del state[kernel.PLANT_SCALE]
    return state


def random_action(n: int, rng: np.random.Generator) -> np.ndarray:
    """Beyond [-1, 1] too (both kernels clip); zero in every seventh env (see random_state)."""
    action = rng.uniform(-1.3, 1.3, (n, 4))
    action[np.arange(n) % 7 == 3] = 0.0
    return action


def assert_same_bits(mode: str, params: np.ndarray, threads: int, plant_scale: bool) -> None:
    model = Quadrotor(QuadrotorConfig(control=mode))
    rng = np.random.default_rng([MODES.index(mode), threads, plant_scale])
    previous = _jit.threads()
    _jit.set_threads(threads)
    try:
        for n in SIZES:
            state = random_state(model, n, rng, plant_scale)
            action = random_action(n, rng)
            large = np.linalg.norm(state["angular_velocity"], axis=1) * H
            assert n < 20 or (large >= kernel.SERIES_MAX_ANGLE).any()  # the fix-up is taken
            for wind in (rng.normal(0, 3, (n, 3)), rng.normal(0, 3, (4, n, 3))):
                copy = {k: v.copy() for k, v in state.items()}
                args = (state, action, wind, N_INNER, H, DECAY)
                fast, fast_path = kernel.quadrotor_step(params, mode, *args)
                ref, ref_path = scalar_step(params, mode, *args)
                assert fast.keys() == ref.keys()
                for key in ref:
                    assert np.array_equal(fast[key], ref[key]), (mode, n, wind.shape, key)
                assert np.array_equal(fast_path, ref_path), (mode, n, wind.shape, "path")
                for key in state:
                    np.testing.assert_array_equal(state[key], copy[key], err_msg=key)
    finally:
        _jit.set_threads(previous)


@pytest.mark.parametrize("plant_scale", [False, True])
@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("mode", MODES)
def test_vectorised_kernel_gives_the_scalar_kernels_bits(
    mode: str, threads: int, plant_scale: bool
) -> None:
    params = Quadrotor(QuadrotorConfig(control=mode))._kernel_params
    assert_same_bits(mode, params, threads, plant_scale)


@pytest.mark.parametrize("threads", [1, 2])
def test_velocity_mode_without_reference_model_gives_the_scalar_kernels_bits(
    threads: int,
) -> None:
    """``reference_tau = 0``: the reference jumps to the setpoint (a variant of its own)."""
    params = Quadrotor(QuadrotorConfig(control="velocity"))._kernel_params.copy()
    assert params[kernel.REFERENCE_TAU] > 0.0
    params[kernel.REFERENCE_TAU] = 0.0
    assert_same_bits("velocity", params, threads, plant_scale=True)


@_jit.njit()
def _kernel_math(x: np.ndarray, y: np.ndarray, out: np.ndarray) -> None:
    for i in range(x.shape[0]):
        out[0, i] = _jit.sqrt(x[i])
        out[1, i] = _jit.c_atan2(y[i], x[i])
        out[2, i] = _jit.c_cos(x[i])
        out[3, i] = _jit.c_sin(x[i])


def test_kernel_math_gives_maths_bits() -> None:
    """The kernel's square root (an LLVM intrinsic) and its unvectorisable C library calls
    give ``math``'s numbers, negative, infinite and NaN arguments included."""
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.normal(0, 3, 500), rng.uniform(0, 1e-3, 100), [0.0, -0.0, np.inf]])
    x = np.concatenate([x, [-np.inf, np.nan, -1.0]])
    y = rng.normal(0, 3, x.size)
    out = np.empty((4, x.size))
    _kernel_math(x, y, out)
    with np.errstate(invalid="ignore"):
        want = np.array(
            [
                [math.sqrt(v) if v >= 0 else math.nan for v in x],
                [math.atan2(b, a) for a, b in zip(x, y, strict=True)],
                [math.cos(v) if math.isfinite(v) else math.nan for v in x],
                [math.sin(v) if math.isfinite(v) else math.nan for v in x],
            ]
        )
    np.testing.assert_array_equal(out, want)
