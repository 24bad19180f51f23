"""The observation assembled from the sensors' histories in one compiled pass (numba): the
numbers of ``np.concatenate([h.reshape(N, -1) for h in histories], axis=1)``, a copy, without
numpy's per-row cost of joining narrow column blocks."""

from __future__ import annotations

import numpy as np

from uavspec.sim._jit import njit


@njit()
def assemble(histories: tuple, size: int) -> np.ndarray:  # type: ignore[type-arg]
    """(N, size) float32 rows: each history (N, stack, width) flattened, in order."""
    n = histories[0].shape[0]
    out = np.empty((n, size), dtype=np.float32)
    for i in range(n):
        col = 0
        for h in histories:
            for k in range(h.shape[1]):
                for j in range(h.shape[2]):
                    out[i, col] = h[i, k, j]
                    col += 1
    return out
