"""Which implementation the simulator's hot paths run: compiled kernels or the numpy reference.

The quadrotor step (:mod:`uavspec.sim.dynamics._quadrotor_kernel`) and the ray casts and
clearances (:mod:`uavspec.sim._geometry_kernel`) exist twice: as readable batched numpy (the
reference, in ``quadrotor.py`` and ``geometry.py``) and as numba kernels that compute each
env on its own (the default, the same equations to rounding, ~1e-12): the ray casts one env
at a time, the quadrotor a block of envs at a time, one per SIMD lane (the helpers at the end
of this module keep its loops vectorisable and its library calls those of the C library).
The point mass's steps and body (:mod:`uavspec.sim.dynamics._point_mass_kernel`) and the
world-frame kinematic sensors (:mod:`uavspec.sensors._world_kernel`) have kernels too, written
operation by operation as their numpy paths, so they give the same numbers bit for bit (the
cosines and sines from the C library, as numpy's here); so do the fleet game's step and
observation (:mod:`uavspec.fleet._step_kernel`, :mod:`uavspec.fleet._observe_kernel`), which
take their ``arctan2`` from numpy (its AVX-512 one rounds differently from the C library's).

Backend, read at every call: ``"numba"`` (default) or ``"numpy"``. Process-wide, set it with
the environment variable ``UAVSPEC_SIM_BACKEND`` before import, with :func:`set_backend`, or for
a block with :func:`use_backend`. Per instance, a dynamics model or a ``BatchedSim`` given
``backend=`` runs that one whatever the process-wide choice: the model reads it in its step
(:func:`resolve`), the simulator runs its reset and step inside :func:`backend_scope` (which
holds for the calling thread only, so sims with different backends can step side by side).
Without numba installed the numpy reference runs.

Kernels are compiled on first use and cached on disk (``cache=True``), so only the first run
after an install or an edit pays the compile time (seconds; the quadrotor step, compiled once
per control mode used, up to half a minute each). The cache folder is named by the kernels'
sources (:mod:`uavspec.sim._kernel_cache`): an edit to a module a kernel calls or reads a
constant of recompiles it, where numba alone would load it stale.

Threads: kernels run on the calling thread unless ``UAVSPEC_SIM_THREADS`` (or
:func:`set_threads`) asks for more; then batches of at least ``PARALLEL_MIN_ENVS`` envs are
split over that many threads (``prange``), on the main thread only (numba's thread pools must
not be entered from two threads at once). One thread is the default because the simulator
usually shares the cores with a trainer, and an OpenMP team that waits on a busy core turns
each parallel call into a wait of a scheduler tick (milliseconds).
"""

from __future__ import annotations

import functools
import math
import os
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, Literal, cast

Backend = Literal["numba", "numpy"]
BACKENDS: tuple[Backend, ...] = ("numba", "numpy")

PARALLEL_MIN_ENVS = 256
"""Smallest batch that is split over threads; smaller ones run on the calling thread."""

try:
    import numba
    from numba.np.unsafe.ndarray import to_fixed_tuple as _numba_to_fixed_tuple
except ImportError:  # pragma: no cover - numba is a dependency; the reference still works
    numba = None  # type: ignore[assignment]

HAVE_NUMBA = numba is not None


def checked(name: str) -> Backend:
    """``name`` as a :data:`Backend`; a ``ValueError`` naming the choices otherwise."""
    if name not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, but got backend={name!r}")
    return cast(Backend, name)


_backend: Backend = checked(os.environ.get("UAVSPEC_SIM_BACKEND", "numba"))
_scoped: ContextVar[Backend | None] = ContextVar("uavspec_sim_backend", default=None)


def backend() -> Backend:
    """The backend in effect: the innermost :func:`backend_scope`'s, else the process-wide
    one; ``"numba"`` only when it is selected and numba imports."""
    chosen = _scoped.get() or _backend  # both checked when set
    return "numba" if chosen == "numba" and HAVE_NUMBA else "numpy"


def resolve(name: str | None) -> Backend:
    """The backend an instance that chose ``name`` runs: ``name`` (``None``: :func:`backend`,
    the one in effect at the call), ``"numpy"`` when numba does not import."""
    if name is None:
        return backend()
    return "numba" if checked(name) == "numba" and HAVE_NUMBA else "numpy"


@contextmanager
def backend_scope(name: str | None) -> Iterator[None]:
    """Run a block with :func:`backend` giving ``name`` in this thread (and context) only,
    over any process-wide choice; ``None`` changes nothing."""
    if name is None:
        yield
        return
    token = _scoped.set(checked(name))
    try:
        yield
    finally:
        _scoped.reset(token)


def set_backend(name: str) -> None:
    """Select ``"numba"`` (compiled kernels) or ``"numpy"`` (the reference) for later calls."""
    global _backend
    _backend = checked(name)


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


_threads = int(os.environ.get("UAVSPEC_SIM_THREADS", "1"))


def threads() -> int:
    """Threads a large batch is split over (1: the calling thread only)."""
    return _threads


def set_threads(n: int) -> None:
    """Split batches of at least ``PARALLEL_MIN_ENVS`` envs over ``n`` >= 1 threads."""
    global _threads
    if n < 1:
        raise ValueError(f"threads must be >= 1, but got n={n}")
    if n > 1 and numba is not None:
        numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))  # type: ignore[attr-defined]
    _threads = n


def use_parallel(n: int) -> bool:
    """Whether a kernel over ``n`` envs should run its thread-parallel variant."""
    return (
        _threads > 1
        and n >= PARALLEL_MIN_ENVS
        and threading.current_thread() is threading.main_thread()
    )


def njit(
    parallel: bool = False, inline: bool = False
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """``numba.njit`` with the project's flags: cached, IEEE arithmetic (no fastmath), numpy's
    error model (``x / 0`` gives inf or nan, as in numpy, instead of raising), no bounds checks;
    the identity without numba (the function then runs as Python).

    ``inline``: inline the function into its callers at numba's level (``inline="always"``).
    Use it for per-env bodies that take many arrays: an array argument of a call that LLVM
    does not inline is passed as a struct of ~7 words, which costs hundreds of ns per call."""

    def wrap(fn: Callable[..., Any]) -> Callable[..., Any]:
        if numba is None:  # pragma: no cover
            return fn
        compile = numba.njit(
            cache=True,
            fastmath=False,
            parallel=parallel,
            nogil=True,
            error_model="numpy",
            inline="always" if inline else "never",
        )
        with _kernel_cache_dir():  # numba picks a function's cache folder as it decorates
            return compile(fn)

    return wrap


@functools.cache
def _kernel_cache() -> str:
    from uavspec.sim._kernel_cache import cache_dir

    config: Any = numba.config
    return cache_dir(config.CACHE_DIR or None)


@contextmanager
def _kernel_cache_dir() -> Iterator[None]:
    """numba's cache folder set to this package's (:mod:`uavspec.sim._kernel_cache`) for a
    block, so that other libraries' cached functions keep theirs."""
    config: Any = numba.config
    before = config.CACHE_DIR
    config.CACHE_DIR = _kernel_cache()
    try:
        yield
    finally:
        config.CACHE_DIR = before


prange: Callable[..., Any] = range if numba is None else numba.prange
"""``numba.prange``: split over threads inside a parallel kernel, ``range`` elsewhere."""


def _to_fixed_tuple(array: Any, length: int) -> tuple[float, ...]:
    return tuple(array[:length])


to_fixed_tuple: Callable[..., Any] = _to_fixed_tuple if numba is None else _numba_to_fixed_tuple
"""``to_fixed_tuple(array, length)``: the first ``length`` (a compile-time constant) entries of
a 1-D array as a tuple, inside a kernel (numba's ``to_fixed_tuple``). Indexed with constants,
the tuple's values stay in registers: no loads that LLVM must assume may alias a store."""


def _llvm_sqrt() -> Callable[..., Any]:
    """``math.sqrt`` inside a kernel as LLVM's ``llvm.sqrt`` intrinsic (the instruction)."""
    from numba.core import types
    from numba.cpython.mathimpl import call_fp_intrinsic
    from numba.extending import intrinsic

    @intrinsic
    def sqrt(typingctx: Any, x: Any) -> Any:
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            return call_fp_intrinsic(builder, "llvm.sqrt.f64", args)

        return types.float64(types.float64), codegen

    return cast(Callable[..., Any], sqrt)


def _c_call(name: str, arity: int) -> Callable[..., Any]:
    """The C library's float64 function ``name`` of ``arity`` (1 or 2) arguments inside a kernel,
    declared without numba's "pure" attributes: LLVM then takes it as a call that may set
    errno, and never vectorises it."""
    from llvmlite import ir
    from numba.core import cgutils, types
    from numba.extending import intrinsic

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        fnty = ir.FunctionType(ir.DoubleType(), [ir.DoubleType()] * arity)
        return builder.call(cgutils.get_or_insert_function(builder.module, fnty, name), args)

    if arity == 1:

        @intrinsic
        def call(typingctx: Any, x: Any) -> Any:
            return types.float64(types.float64), codegen

    else:

        @intrinsic
        def call(typingctx: Any, y: Any, x: Any) -> Any:
            return types.float64(types.float64, types.float64), codegen

    return cast(Callable[..., Any], call)


sqrt: Callable[..., Any] = math.sqrt if numba is None else _llvm_sqrt()
"""``sqrt(x)`` of a float64 in a kernel: the correctly rounded square root, as the C library's
``sqrt`` that ``math.sqrt`` calls, but as an LLVM intrinsic rather than a call, which LLVM
vectorises (it keeps the call where it cannot prove ``x >= 0``: one that may set errno)."""

c_atan2: Callable[..., Any] = math.atan2 if numba is None else _c_call("atan2", 2)
c_cos: Callable[..., Any] = math.cos if numba is None else _c_call("cos", 1)
c_sin: Callable[..., Any] = math.sin if numba is None else _c_call("sin", 1)
"""``math.atan2``, ``math.cos``, ``math.sin`` in a kernel that must give the C library's bits
in a loop LLVM would otherwise vectorise: numba marks the library functions pure, so LLVM may
vectorise a loop of them, into calls of a vector library's versions (Intel SVML, which numba
uses where it is installed), whose results differ in the last bits."""
