"""Compiled spatial outcome tests (numba), one env at a time: the Euclidean distance of two
bodies at the end of every physics step of a decision, as
:class:`uavspec.sim.outcomes.Proximity` computes it, term by term and in its order (the same
numbers to the last bit)."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit()
def within_distance(a: np.ndarray, b: np.ndarray, within: float) -> np.ndarray:
    """(N,) bool: ``|b - a| <= within`` at some end of a physics step, of paths ``a`` and ``b``
    (R_a + 1, N, 3) and (R_b + 1, N, 3) where a path of one point is a body at rest (the
    target) and both others have as many points; a decision's start is not tested, unless
    both are at rest."""
    ra, rb, n = a.shape[0], b.shape[0], a.shape[1]
    points = max(ra, rb)
    first = 1 if points > 1 else 0
    out = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        for k in range(first, points):
            ka = k if ra > 1 else 0
            kb = k if rb > 1 else 0
            d0 = b[kb, i, 0] - a[ka, i, 0]
            d1 = b[kb, i, 1] - a[ka, i, 1]
            d2 = b[kb, i, 2] - a[ka, i, 2]
            if math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) <= within:
                out[i] = True
                break
    return out
