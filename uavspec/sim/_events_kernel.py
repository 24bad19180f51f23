"""Compiled first-event search along each env's path (numba), one env at a time: the tests of
:func:`uavspec.sim.events.detect_events` written per segment, stopping at the first segment on
which any event holds. The arithmetic is the numpy reference's, term by term and in its order
(the distances agree to the last bit; a comparison can only differ on an exact tie). Every
coordinate is loaded as a scalar (no array views in the loop).

:func:`detect` does a decision's whole event test in one pass per env: the swept obstacle
contact (:mod:`uavspec.sim._sweep_kernel`'s tests and culls), the first event, and whether the
clearance at the end lies in the trigger zone (:func:`uavspec.sim._geometry_kernel.
obstacle_clearance`'s arithmetic, trunks surely outside the zone skipped); the same booleans as
those three calls."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._geometry_kernel import _bool, _f64, box_excess
from uavspec.sim._geometry_kernel import _box_sdf as _clearance_box_sdf
from uavspec.sim._jit import njit, prange, use_parallel
from uavspec.sim._sweep_kernel import _horizontal_gap, _segment_min, _sphere_gap


@njit()
def _target_hit(
    a0: float,
    a1: float,
    a2: float,
    b0: float,
    b1: float,
    b2: float,
    c0: float,
    c1: float,
    c2: float,
    radius: float,
) -> bool:
    """Whether segment ``a``-``b`` passes within ``radius`` of ``c`` (closest-point form of
    :func:`uavspec.sim.sweep.segment_point_distance`)."""
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    dd = d0 * d0 + d1 * d1 + d2 * d2
    t = 0.0
    if dd > 0.0:
        t = ((c0 - a0) * d0 + (c1 - a1) * d1 + (c2 - a2) * d2) / max(dd, 1e-300)
        t = min(max(t, 0.0), 1.0)
    e0 = a0 + t * d0 - c0
    e1 = a1 + t * d1 - c1
    e2 = a2 + t * d2 - c2
    return math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) <= radius


@njit()
def first_events(
    path: np.ndarray,
    contact: np.ndarray,
    target: np.ndarray,
    target_radius: float,
    body_radius: float,
    ground: float,
    crash_ground: bool,
    out_of_bounds: bool,
    box_world: bool,
    world: np.ndarray,
) -> np.ndarray:
    """(4, N) bool: success, crash_ground, crash_obstacle, out_of_bounds on the first segment
    of each env's ``path`` (R + 1, N, 3) where any holds (all false if none does).

    ``contact`` (R, N) is the swept obstacle contact (false where obstacle crashes are off);
    ``world`` is ``(x0, x1, y0, y1, ceiling_z)`` for a box world, ``(cx, cy, radius,
    ceiling_z)`` for a cylinder."""
    segments, n = path.shape[0] - 1, path.shape[1]
    out = np.zeros((4, n), dtype=np.bool_)
    w0, w1, w2, w3 = world[0], world[1], world[2], world[3]
    top = world[4] if box_world else w3
    for i in range(n):
        c0, c1, c2 = target[i, 0], target[i, 1], target[i, 2]
        a0, a1, a2 = path[0, i, 0], path[0, i, 1], path[0, i, 2]
        for k in range(segments):
            b0, b1, b2 = path[k + 1, i, 0], path[k + 1, i, 1], path[k + 1, i, 2]
            hit = _target_hit(a0, a1, a2, b0, b1, b2, c0, c1, c2, target_radius)
            low = crash_ground and b2 - body_radius <= ground
            if box_world:
                left = b0 < w0 or b0 > w1 or b1 < w2 or b1 > w3
            else:
                left = math.hypot(b0 - w0, b1 - w1) > w2
            left = out_of_bounds and (left or b2 > top)
            touched = contact[k, i]
            if hit or low or touched or left:
                out[0, i], out[1, i], out[2, i], out[3, i] = hit, low, touched, left
                break
            a0, a1, a2 = b0, b1, b2
    return out


@njit()
def _detect_rows(
    start, stop, path, position, cyl, cyl_mask, box, box_mask, sph, sph_mask, r, ground, it,
    contact_on, target, target_radius, crash_ground, out_of_bounds, box_world, world,
    zone_on, zone_low, zone_high, out,
):  # fmt: skip
    """Envs ``start:stop`` of :func:`detect`, each in one pass; written out in one function
    (a helper that takes arrays costs reference counting or a struct per call and env)."""
    n_seg = path.shape[0] - 1
    hit = np.empty(n_seg, dtype=np.bool_)
    w0, w1, w2, w3 = world[0], world[1], world[2], world[3]
    top = world[4] if box_world else w3
    cut = zone_high + 1e-9 * (1.0 + abs(zone_high))
    for i in range(start, stop):
        for k in range(n_seg):
            hit[k] = False
        lo0, lo1, lo2 = path[0, i, 0], path[0, i, 1], path[0, i, 2]  # the path's bounding box
        hi0, hi1, hi2 = lo0, lo1, lo2
        for k in range(1, n_seg + 1):
            lo0, lo1 = min(lo0, path[k, i, 0]), min(lo1, path[k, i, 1])
            lo2 = min(lo2, path[k, i, 2])
            hi0, hi1 = max(hi0, path[k, i, 0]), max(hi1, path[k, i, 1])
            hi2 = max(hi2, path[k, i, 2])
        # the swept contact: the tests and culls of _sweep_kernel._env_contact (the trunks'
        # cull on scalars, before any array view is taken)
        if contact_on:
            near = 0  # first the cull alone, branch-free (it vectorises): most envs pass none
            for j in range(cyl.shape[1]):
                c0, c1, c2, c3 = cyl[i, j, 0], cyl[i, j, 1], cyl[i, j, 2], cyl[i, j, 3]
                reach = c2 + r
                keep = (not c0 + reach < lo0) & (not c0 - reach > hi0)
                keep &= (not c1 + reach < lo1) & (not c1 - reach > hi1)
                keep &= (not lo2 - ground - c3 > r) & cyl_mask[i, j]
                near += 1 if keep else 0
            for j in range(cyl.shape[1] if near else 0):
                c0, c1, c2, c3 = cyl[i, j, 0], cyl[i, j, 1], cyl[i, j, 2], cyl[i, j, 3]
                reach = c2 + r
                if c0 + reach < lo0 or c0 - reach > hi0 or c1 + reach < lo1 or c1 - reach > hi1:
                    continue
                if lo2 - ground - c3 > r or not cyl_mask[i, j]:
                    continue
                for k in range(n_seg):
                    if hit[k]:
                        continue
                    a, b = path[k, i], path[k + 1, i]
                    if _horizontal_gap(a, b, c0, c1) - c2 > r:
                        continue
                    if min(a[2], b[2]) - ground - c3 > r:
                        continue
                    if _segment_min(0, a, b, cyl[i, j], ground, it) <= r:
                        hit[k] = True
            for j in range(box.shape[1]):
                if not box_mask[i, j]:
                    continue
                o = box[i, j]  # cull: its world bounding box, grown by r
                cs, sn = abs(o[6]), abs(o[7])
                e0, e1, e2 = cs * o[3] + sn * o[4] + r, sn * o[3] + cs * o[4] + r, o[5] + r
                for k in range(n_seg):
                    if hit[k]:
                        continue
                    a, b = path[k, i], path[k + 1, i]
                    if max(a[0], b[0]) < o[0] - e0 or min(a[0], b[0]) > o[0] + e0:
                        continue
                    if max(a[1], b[1]) < o[1] - e1 or min(a[1], b[1]) > o[1] + e1:
                        continue
                    if max(a[2], b[2]) < o[2] - e2 or min(a[2], b[2]) > o[2] + e2:
                        continue
                    if _segment_min(1, a, b, o, ground, it) <= r:
                        hit[k] = True
            for j in range(sph.shape[1]):
                if not sph_mask[i, j]:
                    continue
                for k in range(n_seg):
                    if not hit[k] and _sphere_gap(path[k, i], path[k + 1, i], sph[i, j]) <= r:
                        hit[k] = True
        # the first segment with an event: first_events' tests, in its order
        c0, c1, c2 = target[i, 0], target[i, 1], target[i, 2]
        # a target farther than its radius (and a rounding margin) from the path's bounding
        # box on some axis is missed by every segment: its closest points lie in the box
        reach = target_radius + 1e-9 * (
            1.0 + abs(c0) + abs(c1) + abs(c2) + abs(lo0) + abs(hi0) + abs(lo1) + abs(hi1)
            + abs(lo2) + abs(hi2)
        )  # fmt: skip
        aimed = (not c0 + reach < lo0) & (not c0 - reach > hi0)
        aimed &= (not c1 + reach < lo1) & (not c1 - reach > hi1)
        aimed &= (not c2 + reach < lo2) & (not c2 - reach > hi2)
        a0, a1, a2 = path[0, i, 0], path[0, i, 1], path[0, i, 2]
        out[0, i], out[1, i], out[2, i], out[3, i] = False, False, False, False
        for k in range(n_seg):
            b0, b1, b2 = path[k + 1, i, 0], path[k + 1, i, 1], path[k + 1, i, 2]
            reached = aimed and _target_hit(a0, a1, a2, b0, b1, b2, c0, c1, c2, target_radius)
            low = crash_ground and b2 - r <= ground
            if box_world:
                left = b0 < w0 or b0 > w1 or b1 < w2 or b1 > w3
            else:
                left = math.hypot(b0 - w0, b1 - w1) > w2
            left = out_of_bounds and (left or b2 > top)
            touched = hit[k]
            if reached or low or touched or left:
                out[0, i], out[1, i], out[2, i], out[3, i] = reached, low, touched, left
                break
            a0, a1, a2 = b0, b1, b2
        # the trigger zone: the clearance of _geometry_kernel._clearance_env (its arithmetic)
        # in (zone_low, zone_high]. A trunk surely farther than zone_high (|dx| - radius or
        # |z - mid| - height / 2 above it: each a lower bound of the computed signed distance,
        # as sqrt(x² + y²) >= |x| holds in IEEE arithmetic) cannot change that and is skipped.
        if not zone_on:
            out[4, i] = False
            continue
        px, py, pz = position[i, 0], position[i, 1], position[i, 2]
        best = math.inf
        for k in range(cyl.shape[1]):
            c0, c1, c2, c3 = cyl[i, k, 0], cyl[i, k, 1], cyl[i, k, 2], cyl[i, k, 3]
            ex, ey = px - c0, py - c1
            half = 0.5 * c3
            q1 = abs(pz - ground - half) - half
            if abs(ex) - c2 > cut or abs(ey) - c2 > cut or q1 > cut or not cyl_mask[i, k]:
                continue
            q0 = math.sqrt(ex * ex + ey * ey) - c2
            qa, qb = max(q0, 0.0), max(q1, 0.0)
            best = min(best, math.sqrt(qa * qa + qb * qb) + min(max(q0, q1), 0.0))
        for k in range(box.shape[1]):
            if box_mask[i, k]:
                q0, q1, q2 = box_excess(px, py, pz, box[i, k])
                best = min(best, _clearance_box_sdf(q0, q1, q2))
        for k in range(sph.shape[1]):
            if sph_mask[i, k]:
                x, y, z = px - sph[i, k, 0], py - sph[i, k, 1], pz - sph[i, k, 2]
                best = min(best, math.sqrt(x * x + y * y + z * z) - sph[i, k, 3])
        out[4, i] = best > zone_low and best <= zone_high


CHUNK = 64
"""Envs per :func:`_detect_rows` call of the parallel kernel."""


@njit(parallel=True)
def _detect_parallel(
    path, position, cyl, cyl_mask, box, box_mask, sph, sph_mask, r, ground, it, contact_on,
    target, target_radius, crash_ground, out_of_bounds, box_world, world, zone_on, zone_low,
    zone_high, out,
):  # fmt: skip
    n = path.shape[1]
    for c in prange((n + CHUNK - 1) // CHUNK):
        _detect_rows(
            c * CHUNK, min(n, (c + 1) * CHUNK), path, position, cyl, cyl_mask, box, box_mask,
            sph, sph_mask, r, ground, it, contact_on, target, target_radius, crash_ground,
            out_of_bounds, box_world, world, zone_on, zone_low, zone_high, out,
        )  # fmt: skip


def detect(
    path: np.ndarray,
    position: np.ndarray,
    obstacles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    body_radius: float,
    ground: float,
    iterations: int,
    contact_on: bool,
    target: np.ndarray,
    target_radius: float,
    crash_ground: bool,
    out_of_bounds: bool,
    box_world: bool,
    world: np.ndarray,
    zone: tuple[float, float] | None,
) -> np.ndarray:
    """(5, N) bool: success, crash_ground, crash_obstacle, out_of_bounds as
    :func:`first_events` gives them (the swept contact of
    :func:`uavspec.sim._sweep_kernel.swept_contact` computed in the same pass, where
    ``contact_on``), and whether the clearance at ``position`` (N, 3) lies in ``zone`` =
    ``(low, high]`` (false everywhere for ``None``); one pass per env. ``obstacles`` as
    :func:`uavspec.sim._geometry_kernel.obstacle_clearance` takes them, boxes with 8 columns."""
    cyl, cyl_mask, box, box_mask, sph, sph_mask = obstacles
    n = path.shape[1]
    out = np.empty((5, n), dtype=np.bool_)
    low, high = (0.0, 0.0) if zone is None else zone
    args = (
        _f64(path), _f64(position), _f64(cyl), _bool(cyl_mask), _f64(box), _bool(box_mask),
        _f64(sph), _bool(sph_mask), float(body_radius), float(ground), int(iterations),
        bool(contact_on), _f64(target), float(target_radius), bool(crash_ground),
        bool(out_of_bounds), bool(box_world), world, zone is not None, float(low), float(high),
        out,
    )  # fmt: skip
    if use_parallel(n):
        _detect_parallel(*args)
    else:
        _detect_rows(0, n, *args)
    return out
