"""Compiled accept/reject step of the tree layout sampler (numba), one env at a time.

:func:`uavspec.sim.layout.sample_obstacles` draws every candidate of every tree slot with the
generator first (the same numbers, in the same order, as its numpy reference) and evaluates the
constraints that do not depend on earlier trees (walls, fixed obstacles) in numpy; this kernel
then walks each env's slots in order and keeps the first candidate that also clears the trees
already placed and the keep-out points, with the reference's arithmetic (squared distances
against squared reaches), so layouts are bit-identical to the reference's. With a PCG64
generator, box walls and no fixed obstacles, :func:`place_trees_drawn` does the same without
drawing the candidates it never reads: it generates each candidate's numbers from the
generator's state as it reads them and leaves the generator where the whole draw would.
"""

from __future__ import annotations

import functools
from typing import Any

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


# --- the same layouts without drawing the unused candidates (PCG64 generators) ------------
#
# ``Generator.random`` on a PCG64 bit generator gives the double ``(x >> 11) * 2^-53`` of each
# 64-bit output ``x``: the state (128 bits) steps ``s <- a s + inc`` (mod 2^128) and ``x`` is
# the XSL-RR of the new state. ``u[j, q, i, c]`` of :func:`_place_trees` is draw number
# ``((j * 4 + q) * N + i) * M + c`` of the generator call; a jump of ``d`` draws is the affine
# map ``s <- A_d s + C_d``. So the kernel below starts each (slot, quantity, env) stream from
# the generator's state by such maps and steps it only through the candidates it reads (the
# first valid one is usually among the first few of 64), and the caller sets the generator to
# the state after the whole call: the same numbers, the same trees, the same state after.

_PCG_MULT = (2549297995355413924 << 64) + 4865540595714422341
_MASK64 = (1 << 64) - 1
_MASK128 = (1 << 128) - 1
_LOW32 = np.uint64(0xFFFFFFFF)
_S11, _S32, _S58, _S63 = np.uint64(11), np.uint64(32), np.uint64(58), np.uint64(63)
_ONE, _ZERO = np.uint64(1), np.uint64(0)
_MULT_HI, _MULT_LO = np.uint64(_PCG_MULT >> 64), np.uint64(_PCG_MULT & _MASK64)
_TO_DOUBLE = 1.0 / 9007199254740992.0


@njit()
def _mul64(a: np.uint64, b: np.uint64) -> tuple[np.uint64, np.uint64]:
    """The 128-bit product of two 64-bit words as ``(hi, lo)``."""
    a0, a1, b0, b1 = a & _LOW32, a >> _S32, b & _LOW32, b >> _S32
    p0, p1, p2, p3 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p0 >> _S32) + (p1 & _LOW32) + (p2 & _LOW32)
    return p3 + (p1 >> _S32) + (p2 >> _S32) + (mid >> _S32), (p0 & _LOW32) | (mid << _S32)


@njit()
def _affine(
    a_hi: np.uint64,
    a_lo: np.uint64,
    c_hi: np.uint64,
    c_lo: np.uint64,
    s_hi: np.uint64,
    s_lo: np.uint64,
) -> tuple[np.uint64, np.uint64]:
    """``a s + c`` mod 2^128, each number as ``(hi, lo)`` words."""
    hi, lo = _mul64(a_lo, s_lo)
    hi = hi + a_lo * s_hi + a_hi * s_lo
    lo2 = lo + c_lo
    return hi + c_hi + (_ONE if lo2 < lo else _ZERO), lo2


@njit()
def _double(s_hi: np.uint64, s_lo: np.uint64) -> float:
    """The double that ``Generator.random`` makes of the output at state ``s``."""
    x = s_hi ^ s_lo
    rot = s_hi >> _S58
    x = (x >> rot) | (x << ((_ZERO - rot) & _S63))
    return float(x >> _S11) * _TO_DOUBLE


@njit()
def _place_trees_pcg(
    start: np.ndarray,
    inc: np.ndarray,
    env_map: np.ndarray,
    step_map: np.ndarray,
    slots: int,
    m: int,
    bounds: np.ndarray,
    count: np.ndarray,
    keep_out: np.ndarray,
    min_spacing: float,
    keep_out_distance: float,
    trees: np.ndarray,
    mask: np.ndarray,
) -> np.ndarray:
    """:func:`_place_trees` (box walls, no fixed obstacles) with each candidate's four draws
    generated as it is read: ``start``, ``inc`` (hi, lo) the generator's state and increment,
    ``env_map`` the jump (A_hi, A_lo, C_hi, C_lo) of ``m`` draws, ``step_map`` that of ``N *
    m`` draws (from one quantity or slot to the next). Returns the state after all ``slots *
    4 * N * m`` draws as (hi, lo)."""
    # the jumps to the first draw of each slot and quantity of env 0: ((j * 4 + q) * N * m)
    slot_maps = np.empty((slots, 4, 4), dtype=np.uint64)
    a_hi, a_lo, c_hi, c_lo = _ZERO, _ONE, _ZERO, _ZERO  # the identity
    sa_hi, sa_lo, sc_hi, sc_lo = step_map[0], step_map[1], step_map[2], step_map[3]
    for j in range(slots):
        for q in range(4):
            slot_maps[j, q, 0], slot_maps[j, q, 1] = a_hi, a_lo
            slot_maps[j, q, 2], slot_maps[j, q, 3] = c_hi, c_lo
            c_hi, c_lo = _affine(sa_hi, sa_lo, sc_hi, sc_lo, c_hi, c_lo)
            a_hi, a_lo = _affine(sa_hi, sa_lo, _ZERO, _ZERO, a_hi, a_lo)
    end = np.empty(2, dtype=np.uint64)
    end[0], end[1] = _affine(a_hi, a_lo, c_hi, c_lo, start[0], start[1])
    inc_hi, inc_lo = inc[0], inc[1]
    rlo, rspan = bounds[2, 0], bounds[2, 1] - bounds[2, 0]
    hlo, hspan = bounds[3, 0], bounds[3, 1] - bounds[3, 0]
    xlo, xspan = bounds[0, 0], bounds[0, 1] - bounds[0, 0]
    ylo, yspan = bounds[1, 0], bounds[1, 1] - bounds[1, 0]
    e_hi, e_lo = start[0], start[1]  # the state before env i's first draw of slot 0
    for i in range(trees.shape[0]):
        for j in range(min(count[i], slots)):
            g = slot_maps[j]
            x_hi, x_lo = _affine(g[0, 0], g[0, 1], g[0, 2], g[0, 3], e_hi, e_lo)
            y_hi, y_lo = _affine(g[1, 0], g[1, 1], g[1, 2], g[1, 3], e_hi, e_lo)
            r_hi, r_lo = _affine(g[2, 0], g[2, 1], g[2, 2], g[2, 3], e_hi, e_lo)
            for c in range(m):
                x_hi, x_lo = _affine(_MULT_HI, _MULT_LO, inc_hi, inc_lo, x_hi, x_lo)
                y_hi, y_lo = _affine(_MULT_HI, _MULT_LO, inc_hi, inc_lo, y_hi, y_lo)
                r_hi, r_lo = _affine(_MULT_HI, _MULT_LO, inc_hi, inc_lo, r_hi, r_lo)
                cr = rlo + rspan * _double(r_hi, r_lo)
                cx = xlo + xspan * _double(x_hi, x_lo)
                cy = ylo + yspan * _double(y_hi, y_lo)
                inside = (
                    cx - cr >= bounds[4, 0]
                    and cx + cr <= bounds[4, 1]
                    and cy - cr >= bounds[5, 0]
                    and cy + cr <= bounds[5, 1]
                )
                if not inside:
                    continue
                if _clear(i, j, cx, cy, cr, trees, mask, keep_out, min_spacing, keep_out_distance):
                    h_hi, h_lo = _affine(g[3, 0], g[3, 1], g[3, 2], g[3, 3], e_hi, e_lo)
                    for _ in range(c + 1):
                        h_hi, h_lo = _affine(_MULT_HI, _MULT_LO, inc_hi, inc_lo, h_hi, h_lo)
                    trees[i, j, 0], trees[i, j, 1] = cx, cy
                    trees[i, j, 2], trees[i, j, 3] = cr, hlo + hspan * _double(h_hi, h_lo)
                    mask[i, j] = True
                    break
        e_hi, e_lo = _affine(env_map[0], env_map[1], env_map[2], env_map[3], e_hi, e_lo)
    return end


@functools.lru_cache(maxsize=256)
def _jump(d: int, inc: int) -> tuple[int, int]:
    """``(A, C)``: ``d`` steps of the PCG64 state as one affine map (mod 2^128)."""
    a, c, mult, plus = 1, 0, _PCG_MULT, inc
    while d:
        if d & 1:
            a, c = (a * mult) & _MASK128, (c * mult + plus) & _MASK128
        plus, mult = ((mult + 1) * plus) & _MASK128, (mult * mult) & _MASK128
        d >>= 1
    return a, c


def _words(*values: int) -> list[int]:
    return [w for v in values for w in (v >> 64, v & _MASK64)]


def place_trees_drawn(
    rng: np.random.Generator,
    shape: tuple[int, int, int, int],
    bounds: np.ndarray,
    count: np.ndarray,
    keep_out: np.ndarray,
    min_spacing: float,
    keep_out_distance: float,
) -> tuple[np.ndarray, np.ndarray] | None:
    """:func:`place_trees` of ``u = rng.random(shape)`` (box walls, no fixed obstacles), the
    generator left as that call leaves it, without drawing the candidates it never reads; None
    (nothing drawn) unless ``rng`` runs on a PCG64 bit generator."""
    bit = rng.bit_generator
    slots, quantities, n, m = shape
    if type(bit) is not np.random.PCG64 or quantities != 4:
        return None
    state: dict[str, Any] = dict(bit.state)
    s0, inc = int(state["state"]["state"]), int(state["state"]["inc"])
    env_a, env_c = _jump(m, inc)
    step_a, step_c = _jump(n * m, inc)
    trees = np.zeros((n, slots, 4))
    mask = np.zeros((n, slots), dtype=np.bool_)
    end = _place_trees_pcg(
        np.array(_words(s0), dtype=np.uint64), np.array(_words(inc), dtype=np.uint64),
        np.array(_words(env_a, env_c), dtype=np.uint64),
        np.array(_words(step_a, step_c), dtype=np.uint64), slots, m,
        np.ascontiguousarray(bounds, dtype=np.float64),
        np.ascontiguousarray(count, dtype=np.int64),
        np.ascontiguousarray(keep_out, dtype=np.float64), float(min_spacing),
        float(keep_out_distance), trees, mask,
    )  # fmt: skip
    state["state"] = {"state": (int(end[0]) << 64) | int(end[1]), "inc": inc}
    bit.state = state  # type: ignore[assignment]  # has_uint32 and uinteger kept
    return trees, mask


__all__ = ["place_trees", "place_trees_drawn"]
