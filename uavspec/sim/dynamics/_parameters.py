"""A compiled kernel's parameters as a frozen dataclass: named fields in, one vector out.

A dynamics kernel reads its constants from one (P,) float64 array (numba passes one array for
the price of one argument). Its layout is the dataclass's field order: a ``float`` field takes
one slot, a ``Vec3`` field three (x, y, z). The kernel module binds each field's first index
(:meth:`KernelParameters.offsets`) to a module-level constant named as the field in upper case
(``mass`` -> ``MASS``), which numba freezes into the compiled code::

    @dataclass(frozen=True)
    class FixedWingParameters(KernelParameters):
        mass: float        # [kg]
        inertia: Vec3      # [kg m^2]

    _AT = FixedWingParameters.offsets()
    MASS = _AT["mass"]                  # p[MASS]
    INERTIA = _AT["inertia"]            # p[INERTIA], p[INERTIA + 1], p[INERTIA + 2]

Keep the dataclass in the kernel's own file: numba's on-disk cache is keyed on that file, so a
change of the layout recompiles the kernel.
"""

from __future__ import annotations

import dataclasses
from typing import get_args, get_type_hints

import numpy as np

Vec3 = tuple[float, float, float]
"""A 3-vector field: three consecutive slots."""


@dataclasses.dataclass(frozen=True)
class KernelParameters:
    """Base of a kernel's parameter dataclass; subclasses declare ``float`` and ``Vec3`` fields."""

    @classmethod
    def widths(cls) -> dict[str, int]:
        """Slots of each field, in field order (1 for a ``float``, 3 for a ``Vec3``)."""
        hints = get_type_hints(cls)
        widths = {}
        for field in dataclasses.fields(cls):
            hint = hints[field.name]
            if hint is float:
                widths[field.name] = 1
            elif hint == Vec3:
                widths[field.name] = len(get_args(hint))
            else:
                raise TypeError(
                    f"kernel parameter {cls.__name__}.{field.name} must be float or Vec3, "
                    f"but got {hint}"
                )
        return widths

    @classmethod
    def offsets(cls) -> dict[str, int]:
        """The first index of each field in :meth:`pack`'s vector, in field order."""
        out, start = {}, 0
        for name, width in cls.widths().items():
            out[name] = start
            start += width
        return out

    @classmethod
    def size(cls) -> int:
        """P, the length of the packed vector."""
        return sum(cls.widths().values())

    def pack(self) -> np.ndarray:
        """(P,) float64 vector of the fields in order (:meth:`offsets` says where each is)."""
        values: list[float] = []
        for name, width in self.widths().items():
            value = getattr(self, name)
            part = [float(value)] if width == 1 else [float(v) for v in value]
            if len(part) != width:
                raise ValueError(f"{name} must have {width} components, but got {value!r}")
            values += part
        return np.array(values, dtype=np.float64)


__all__ = ["KernelParameters", "Vec3"]
