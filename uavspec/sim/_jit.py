"""Which implementation the simulator's hot paths run: compiled kernels or the numpy reference.

The quadrotor step (:mod:`uavspec.sim.dynamics._quadrotor_kernel`) and the ray casts and
clearances (:mod:`uavspec.sim._geometry_kernel`) exist twice: as readable batched numpy (the
reference, in ``quadrotor.py`` and ``geometry.py``) and as numba kernels that loop over envs
and compute each env on its own (the default, the same equations to rounding, ~1e-12).

Backend, read at every call: ``"numba"`` (default) or ``"numpy"``; set it with the
environment variable ``UAVSPEC_SIM_BACKEND`` before import, with :func:`set_backend`, or for a
block with :func:`use_backend`. Without numba installed the numpy reference runs.

Kernels are compiled on first use and cached on disk (``cache=True``), so only the first run
after an install or an edit pays the compile time (seconds). Envs are split over threads
(``prange``) from ``PARALLEL_MIN_ENVS`` envs up, and only on the main thread, since numba's
default thread pool must not be entered from two threads at once.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, Literal

Backend = Literal["numba", "numpy"]
BACKENDS: tuple[Backend, ...] = ("numba", "numpy")

PARALLEL_MIN_ENVS = 256
"""Smallest batch that is split over threads; smaller ones run on the calling thread."""

try:
    import numba

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - numba is a dependency; the reference still works
    numba = None
    HAVE_NUMBA = False


def _checked(name: str) -> Backend:
    if name not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, but got backend={name!r}")
    return name  # type: ignore[return-value]


_backend: Backend = _checked(os.environ.get("UAVSPEC_SIM_BACKEND", "numba"))


def backend() -> Backend:
    """The backend in effect: ``"numba"`` only when it is selected and numba imports."""
    return "numba" if _backend == "numba" and HAVE_NUMBA else "numpy"


def set_backend(name: str) -> None:
    """Select ``"numba"`` (compiled kernels) or ``"numpy"`` (the reference) for later calls."""
    global _backend
    _backend = _checked(name)


@contextmanager
def use_backend(name: str) -> Iterator[None]:
    """Run a block with backend ``name``, then restore the previous one."""
    global _backend
    previous = _backend
    set_backend(name)
    try:
        yield
    finally:
        _backend = previous


def use_parallel(n: int) -> bool:
    """Whether a kernel over ``n`` envs should run its thread-parallel variant."""
    return n >= PARALLEL_MIN_ENVS and threading.current_thread() is threading.main_thread()


def njit(parallel: bool = False) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """``numba.njit`` with the project's flags: cached, IEEE arithmetic (no fastmath), numpy's
    error model (``x / 0`` gives inf or nan, as in numpy, instead of raising), no bounds checks;
    the identity without numba (the function then runs as Python)."""

    def wrap(fn: Callable[..., Any]) -> Callable[..., Any]:
        if numba is None:  # pragma: no cover
            return fn
        return numba.njit(
            cache=True, fastmath=False, parallel=parallel, nogil=True, error_model="numpy"
        )(fn)

    return wrap


def prange(*args: int) -> range:
    """``numba.prange`` inside a parallel kernel, ``range`` elsewhere."""
    return range(*args)


if numba is not None:
    prange = numba.prange  # type: ignore[assignment]  # noqa: F811
