"""Per-env airframe factors (mass, thrust coefficient): the plant changes, the controller not."""

from __future__ import annotations

import numpy as np
import pytest

from uavspec.sim import _jit
from uavspec.sim.dynamics._quadrotor_kernel import PLANT_SCALE
from uavspec.sim.dynamics.quadrotor import Quadrotor, QuadrotorConfig

SCALES = np.array([[1.0, 1.0], [1.3, 1.0], [1.0, 1.3], [0.8, 0.9]])


def _fly(backend: str, scale: np.ndarray | None, control: str = "attitude", steps: int = 50):
    model = Quadrotor(QuadrotorConfig(control=control))
    n = len(SCALES)
    state = model.initial_state(np.tile([0.0, 0.0, 10.0], (n, 1)), np.zeros(n))
    if scale is None:
        del state[PLANT_SCALE]  # a state written before the factors existed
    else:
        state[PLANT_SCALE] = scale.copy()
    hover = np.zeros((n, 4))  # throttle 0 = the nominal hover thrust, level
    winds = np.zeros((5, n, 3))
    with _jit.use_backend(backend):
        for _ in range(steps):
            state = model.step_repeated(state, hover, winds, 0.02)
    return state


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_heavier_airframe_sinks_and_stronger_rotors_climb_at_nominal_hover(backend: str) -> None:
    z = _fly(backend, SCALES)["position"][:, 2]
    assert abs(z[0] - 10.0) < 1e-6  # nominal: hovers
    assert z[1] < 9.0  # 30 % heavier: sinks
    assert z[2] > 11.0  # 30 % more thrust: climbs
    assert z[3] > 11.0  # lighter (0.8) outweighs weaker rotors (0.9)


def test_backends_agree_with_plant_scales() -> None:
    for control in ("attitude", "velocity"):
        fast = _fly("numba", SCALES, control, steps=20)
        reference = _fly("numpy", SCALES, control, steps=20)
        for key in ("position", "velocity", "quaternion", "rotor_speed"):
            np.testing.assert_allclose(fast[key], reference[key], rtol=1e-9, atol=1e-9)
        np.testing.assert_array_equal(fast[PLANT_SCALE], SCALES)  # carried, never changed


def test_unit_scales_equal_a_state_without_factors_bit_for_bit() -> None:
    for backend in ("numba", "numpy"):
        ones = _fly(backend, np.ones((4, 2)), steps=10)
        nominal = _fly(backend, None, steps=10)
        for key in ("position", "velocity", "quaternion", "rotor_speed"):
            np.testing.assert_array_equal(ones[key], nominal[key])
