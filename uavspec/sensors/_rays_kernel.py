"""The ray sensor's whole reading in one compiled pass (numba), one env at a time.

Per env: the world directions of the sensor-frame rays (heading frame: turned by the yaw
``psi = atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))``; body frame: by the attitude's rotation
matrix), the casts of :func:`uavspec.sim._geometry_kernel._cast_env`, and the per-ray encoding
``[one-hot of the tag ..., miss, distance / max_length]`` of :mod:`uavspec.sensors.rays`. The
same equations as the numpy path of ``Rays.read`` to rounding (~1e-15 in the directions).
"""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._geometry_kernel import (
    _bool,
    _cast_env,
    _f64,
    cast_scratch,
    ray_fan,
    ray_groups,
)
from uavspec.sim._jit import njit
from uavspec.sim.types import oriented_boxes


@njit(inline=True)
def _directions_env(
    i: int, q: np.ndarray, local: np.ndarray, body_frame: bool, out: np.ndarray
) -> None:
    """``out`` (R, 3): the local rays (R, 3) in the world frame at env ``i``'s attitude."""
    w, x, y, z = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
    if body_frame:
        m00, m01, m02 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
        m10, m11, m12 = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
        m20, m21, m22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
        for r in range(local.shape[0]):
            lx, ly, lz = local[r, 0], local[r, 1], local[r, 2]
            out[r, 0] = m00 * lx + m01 * ly + m02 * lz
            out[r, 1] = m10 * lx + m11 * ly + m12 * lz
            out[r, 2] = m20 * lx + m21 * ly + m22 * lz
        return
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    c, s = math.cos(yaw), math.sin(yaw)
    for r in range(local.shape[0]):
        lx, ly = local[r, 0], local[r, 1]
        out[r, 0] = c * lx - s * ly
        out[r, 1] = s * lx + c * ly
        out[r, 2] = local[r, 2]


@njit(inline=True)
def _encode_env(
    i: int, dist: np.ndarray, tag: np.ndarray, codes: np.ndarray, max_length: float, out: np.ndarray
) -> None:
    """Row ``i`` of ``out`` (N, R * (T + 2)) float32 from the casts' ``dist`` and ``tag`` (R,)."""
    t = codes.shape[0]
    width = t + 2
    row = out[i]
    for j in range(tag.shape[0]):  # branch-free: the tags of neighbouring rays vary
        base = j * width
        code = tag[j]
        seen = 0.0
        for k in range(t):
            hit = 1.0 if code == codes[k] else 0.0
            row[base + k] = hit
            seen += hit
        ratio = dist[j] / max_length  # kept for a hit only (a miss reads 1)
        row[base + t] = 1.0 if seen == 0.0 else 0.0
        row[base + t + 1] = 1.0 if seen == 0.0 else ratio


@njit()
def _read_serial(
    origins, attitudes, local, body_frame, codes, max_length, ground, cyl, cyl_mask, box,
    box_mask, sph, sph_mask, target, target_radius, ceiling, has_ceiling, walls_kind, walls,
    groups, fan, out,
):  # fmt: skip
    # per-env work arrays, reused from env to env (they stay in L1 cache)
    n_rays = local.shape[0]
    directions = np.empty((n_rays, 3))
    dist = np.empty(n_rays)
    tag = np.empty(n_rays, dtype=np.int8)
    scratch = cast_scratch(n_rays, cyl, box, sph)
    for i in range(origins.shape[0]):
        _directions_env(i, attitudes, local, body_frame, directions)
        _cast_env(
            i, origins, directions, max_length, ground, cyl, cyl_mask, box, box_mask, sph,
            sph_mask, target, target_radius, ceiling, has_ceiling, walls_kind, walls, groups,
            fan, scratch, dist, tag,
        )  # fmt: skip
        _encode_env(i, dist, tag, codes, max_length, out)


def read_rays(
    origins: np.ndarray,
    attitudes: np.ndarray,
    local: np.ndarray,
    body_frame: bool,
    codes: np.ndarray,
    max_length: float,
    ground: float,
    obstacles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    target: np.ndarray,
    target_radius: float,
    ceiling: float | None,
    walls: tuple[int, np.ndarray],
    groups: tuple[np.ndarray, np.ndarray] | None = None,
    fan: np.ndarray | None = None,
) -> np.ndarray:
    """(N, R * (len(codes) + 2)) float32 readings of rays ``local`` (R, 3) from ``origins``
    (N, 3) at ``attitudes`` (N, 4); the other arguments as in
    :func:`uavspec.sim._geometry_kernel.cast_rays`. ``groups``: rays sharing a horizontal
    direction (:func:`~uavspec.sim._geometry_kernel.ray_groups` of ``local``; only for the
    heading frame, where the rays turn about z alone); default one group per ray. ``fan``: the
    two rays that bound the horizontal directions (:func:`~uavspec.sim._geometry_kernel.
    ray_fan` of ``local``; heading frame only); default none."""
    cyl, cyl_mask, box, box_mask, sph, sph_mask = obstacles
    box = oriented_boxes(box)
    origins = _f64(origins)
    n, r = origins.shape[0], local.shape[0]
    out = np.empty((n, r * (codes.shape[0] + 2)), dtype=np.float32)
    _read_serial(
        origins, _f64(attitudes), _f64(local), bool(body_frame),
        np.ascontiguousarray(codes, dtype=np.int8), float(max_length), float(ground),
        _f64(cyl), _bool(cyl_mask), _f64(box), _bool(box_mask), _f64(sph), _bool(sph_mask),
        _f64(np.broadcast_to(target, (n, 3))), float(target_radius),
        0.0 if ceiling is None else float(ceiling), ceiling is not None,
        walls[0], _f64(walls[1]), ray_groups(None, r) if groups is None else groups,
        ray_fan(None) if fan is None else fan, out,
    )  # fmt: skip
    return out


__all__ = ["read_rays"]
