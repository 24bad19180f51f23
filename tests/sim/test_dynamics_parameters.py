"""Kernel parameters packed from a dataclass: field order is index order, named constants agree."""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass

import numpy as np
import pytest

import uavspec.sim.dynamics  # noqa: F401  (imports every model, so every parameter class)
from uavspec.sim.dynamics import _quadrotor_kernel as kernel
from uavspec.sim.dynamics._parameters import KernelParameters, Vec3
from uavspec.sim.dynamics.quadrotor import QuadrotorConfig, kernel_parameters


@dataclass(frozen=True)
class Toy(KernelParameters):
    mass: float
    inertia: Vec3
    gain: float


def test_fields_pack_in_order_with_three_slots_per_vector() -> None:
    toy = Toy(mass=2.0, inertia=(0.1, 0.2, 0.3), gain=-4.0)
    assert Toy.widths() == {"mass": 1, "inertia": 3, "gain": 1}
    assert Toy.offsets() == {"mass": 0, "inertia": 1, "gain": 4}
    assert Toy.size() == 5
    packed = toy.pack()
    assert packed.dtype == np.float64
    np.testing.assert_array_equal(packed, [2.0, 0.1, 0.2, 0.3, -4.0])


def test_only_floats_and_vectors_are_parameters() -> None:
    @dataclass(frozen=True)
    class Bad(KernelParameters):
        mode: str

    with pytest.raises(TypeError, match=r"Bad\.mode must be float or Vec3"):
        Bad.widths()


def test_a_vector_needs_three_components() -> None:
    with pytest.raises(ValueError, match="inertia must have 3 components"):
        Toy(mass=1.0, inertia=(1.0, 2.0), gain=0.0).pack()  # type: ignore[arg-type]


PARAMETER_CLASSES = sorted(
    (c for c in KernelParameters.__subclasses__() if c.__module__.startswith("uavspec.")),
    key=lambda c: c.__name__,
)


@pytest.mark.parametrize("cls", PARAMETER_CLASSES, ids=lambda c: c.__name__)
def test_every_kernel_names_each_field_at_its_offset(cls: type[KernelParameters]) -> None:
    module = importlib.import_module(cls.__module__)
    for name, offset in cls.offsets().items():
        assert getattr(module, name.upper()) == offset, name
    assert cls.size() == module.N_PARAMETERS


def test_the_quadrotor_kernel_reads_the_configs_values() -> None:
    config = QuadrotorConfig(mass=1.5, inertia=(0.01, 0.02, 0.03), max_tilt_deg=45.0)
    p = kernel_parameters(config).pack()
    assert p.shape == (kernel.N_PARAMETERS,) == (52,)
    assert p[kernel.MASS] == 1.5
    assert p[kernel.HOVER_THRUST] == 1.5 * 9.81
    assert p[kernel.HALF_ARM] == 0.25 / math.sqrt(2.0)
    assert p[kernel.MAX_TILT] == math.radians(45.0)
    np.testing.assert_array_equal(p[kernel.INERTIA : kernel.INERTIA + 3], [0.01, 0.02, 0.03])
    np.testing.assert_array_equal(p[kernel.RATE_D : kernel.RATE_D + 3], [0.0, 0.0, 0.0])
    assert kernel.RATE_D + 3 == kernel.N_PARAMETERS  # the last field closes the vector
