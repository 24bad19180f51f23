"""Compiled accept/reject step of the tree layout sampler (numba), one env at a time.

:func:`uavspec.sim.layout.sample_obstacles` draws every candidate of every tree slot with the
generator first (the same numbers, in the same order, as its numpy reference) and evaluates the
constraints that do not depend on earlier trees (walls, fixed obstacles) in numpy; this kernel
then walks each env's slots in order and keeps the first candidate that also clears the trees
already placed and the keep-out points, with the reference's arithmetic (squared distances
against squared reaches), so layouts are bit-identical to the reference's.
"""

from __future__ import annotations

import numpy as np

from uavspec.sim._jit import njit


@njit()
def _place_trees(
    u: np.ndarray,
    bounds: np.ndarray,
    xy_given: bool,
    x: np.ndarray,
    y: np.ndarray,
    ok: np.ndarray,
    count: np.ndarray,
    keep_out: np.ndarray,
    min_spacing: float,
    keep_out_distance: float,
    trees: np.ndarray,
    mask: np.ndarray,
) -> None:
    """Fill ``trees`` (N, K, 4) and ``mask`` (N, K) from uniform draws ``u`` (K, 4, N, M).

    Candidate ``c`` of slot ``j`` and env ``i`` is ``(a + (b - a) u[j, q, i, c])`` for its four
    quantities ``q`` (x, y, radius, height) with ``bounds[q] = (a, b)``; with ``xy_given`` its
    axis is ``(x, y)[j, i, c]`` and ``ok[j, i, c]`` says whether it passed the walls and fixed
    obstacles, otherwise the walls are the box ``bounds[4] = (x0, x1)``, ``bounds[5] = (y0,
    y1)`` and there are no fixed obstacles. Slot ``j < count[i]`` takes the first valid
    candidate whose squared centre distance to every placed tree ``k`` is at least
    ``(min_spacing + r_k + r)^2`` and to every keep-out point (N, P, 3) at least
    ``(keep_out_distance + r)^2``; a slot with none stays empty (masked out, zeros)."""
    slots, m = u.shape[0], u.shape[3]
    rlo, rspan = bounds[2, 0], bounds[2, 1] - bounds[2, 0]
    hlo, hspan = bounds[3, 0], bounds[3, 1] - bounds[3, 0]
    for i in range(u.shape[2]):
        for j in range(min(count[i], slots)):
            for c in range(m):
                cr = rlo + rspan * u[j, 2, i, c]
                if xy_given:
                    if not ok[j, i, c]:
                        continue
                    cx, cy = x[j, i, c], y[j, i, c]
                else:
                    cx = bounds[0, 0] + (bounds[0, 1] - bounds[0, 0]) * u[j, 0, i, c]
                    cy = bounds[1, 0] + (bounds[1, 1] - bounds[1, 0]) * u[j, 1, i, c]
                    inside = (
                        cx - cr >= bounds[4, 0]
                        and cx + cr <= bounds[4, 1]
                        and cy - cr >= bounds[5, 0]
                        and cy + cr <= bounds[5, 1]
                    )
                    if not inside:
                        continue
                if _clear(i, j, cx, cy, cr, trees, mask, keep_out, min_spacing, keep_out_distance):
                    trees[i, j, 0], trees[i, j, 1] = cx, cy
                    trees[i, j, 2], trees[i, j, 3] = cr, hlo + hspan * u[j, 3, i, c]
                    mask[i, j] = True
                    break


@njit()
def _clear(
    i: int,
    j: int,
    cx: float,
    cy: float,
    cr: float,
    trees: np.ndarray,
    mask: np.ndarray,
    keep_out: np.ndarray,
    min_spacing: float,
    keep_out_distance: float,
) -> bool:
    """Whether a trunk at ``(cx, cy)`` of radius ``cr`` clears env ``i``'s trees before slot
    ``j`` and its keep-out points (the reference's squared comparisons)."""
    for k in range(j):
        if mask[i, k]:
            ex, ey = cx - trees[i, k, 0], cy - trees[i, k, 1]
            reach = min_spacing + trees[i, k, 2] + cr
            if not ex * ex + ey * ey >= reach * reach:
                return False
    reach = keep_out_distance + cr
    for p in range(keep_out.shape[1]):
        ex, ey = cx - keep_out[i, p, 0], cy - keep_out[i, p, 1]
        if not ex * ex + ey * ey >= reach * reach:
            return False
    return True


def place_trees(
    u: np.ndarray,
    bounds: np.ndarray,
    count: np.ndarray,
    keep_out: np.ndarray,
    min_spacing: float,
    keep_out_distance: float,
    given: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """``(trees, mask)`` (N, K, 4), (N, K) from draws ``u`` (K, 4, N, M) and ``bounds`` (6, 2);
    ``given`` = candidate axes and validity ``(x, y, ok)`` (K, N, M) each, or None to derive
    them from ``u`` in the box ``bounds[4:6]``. See :func:`_place_trees`."""
    slots, n = u.shape[0], u.shape[2]
    trees = np.zeros((n, slots, 4))
    mask = np.zeros((n, slots), dtype=np.bool_)
    if given is None:
        dummy = np.zeros((1, 1, 1))
        x, y, ok = dummy, dummy, np.zeros((1, 1, 1), dtype=np.bool_)
    else:
        x, y, ok = (np.ascontiguousarray(a) for a in given)
    _place_trees(
        u, np.ascontiguousarray(bounds, dtype=np.float64), given is not None, x, y, ok,
        np.ascontiguousarray(count, dtype=np.int64),
        np.ascontiguousarray(keep_out, dtype=np.float64), float(min_spacing),
        float(keep_out_distance), trees, mask,
    )  # fmt: skip
    return trees, mask


__all__ = ["place_trees"]
