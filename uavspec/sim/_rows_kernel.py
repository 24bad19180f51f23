"""Compiled row copies (numba) for the game's dead agents: a copy of an array with some rows
taken from another, without numpy's per-call cost of fancy indexing (the same values)."""

from __future__ import annotations

import numpy as np

from uavspec.sim._jit import njit


@njit()
def keep_rows(new: np.ndarray, old: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """A copy of ``new`` (N, K) float64 with the ``rows`` (int) of ``old`` (N, K)."""
    out = new.copy()
    for i in rows:
        for j in range(out.shape[1]):
            out[i, j] = old[i, j]
    return out


@njit()
def keep_path_rows(path: np.ndarray, start: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """A copy of ``path`` (R, N, 3) float64 whose ``rows`` stay at ``start`` (N, 3)."""
    out = path.copy()
    for k in range(out.shape[0]):
        for i in rows:
            for j in range(3):
                out[k, i, j] = start[i, j]
    return out
