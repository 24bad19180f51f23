"""Compiled readings of the body-state sensors (numba), one env at a time.

The same equations, in the same order, as the numpy paths of :class:`~uavspec.sensors.imu.Imu`
and :class:`~uavspec.sensors.target_relative.TargetRelative` (ZYX Euler angles of
:func:`uavspec.sim.rotation.quat_to_euler`, the rotation matrix of
:func:`~uavspec.sim.rotation.quat_to_matrix`), computed in float64 and rounded to float32 once
at the end; only the transcendental functions come from another library (~1 ulp in float64,
almost never visible in float32).
"""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit


@njit(inline=True)
def _matrix(q: np.ndarray, i: int) -> tuple:
    """Row-major 9-tuple of the rotation matrix (body -> world) of quaternion row ``i``."""
    w, x, y, z = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
    return (
        1 - 2 * (y * y + z * z),
        2 * (x * y - w * z),
        2 * (x * z + w * y),
        2 * (x * y + w * z),
        1 - 2 * (x * x + z * z),
        2 * (y * z - w * x),
        2 * (x * z - w * y),
        2 * (y * z + w * x),
        1 - 2 * (x * x + y * y),
    )


@njit(inline=True)
def _yaw(q: np.ndarray, i: int) -> float:
    w, x, y, z = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


@njit()
def _imu(vel, q, omega, velocity_scale, rate_scale, include_yaw, out):
    for i in range(q.shape[0]):
        m = _matrix(q, i)
        v0, v1, v2 = vel[i, 0], vel[i, 1], vel[i, 2]
        w, x, y, z = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        out[i, 0] = (m[0] * v0 + m[3] * v1 + m[6] * v2) / velocity_scale
        out[i, 1] = (m[1] * v0 + m[4] * v1 + m[7] * v2) / velocity_scale
        out[i, 2] = (m[2] * v0 + m[5] * v1 + m[8] * v2) / velocity_scale
        roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
        pitch = math.asin(min(max(2 * (w * y - z * x), -1.0), 1.0))
        out[i, 3] = roll / np.pi
        out[i, 4] = pitch / np.pi
        k = 5
        if include_yaw:
            yaw = _yaw(q, i)
            out[i, 5] = math.sin(yaw)
            out[i, 6] = math.cos(yaw)
            k = 7
        out[i, k] = omega[i, 0] / rate_scale
        out[i, k + 1] = omega[i, 1] / rate_scale
        out[i, k + 2] = omega[i, 2] / rate_scale


def imu_reading(
    velocity: np.ndarray,
    attitude: np.ndarray,
    angular_velocity: np.ndarray,
    velocity_scale: float,
    rate_scale: float,
    include_yaw: bool,
) -> np.ndarray:
    """(N, 10) float32 (N, 8 without the yaw pair) IMU readings, as ``Imu.read``."""
    n = attitude.shape[0]
    out = np.empty((n, 10 if include_yaw else 8), dtype=np.float32)
    _imu(
        _f64(velocity), _f64(attitude), _f64(angular_velocity), float(velocity_scale),
        float(rate_scale), bool(include_yaw), out,
    )  # fmt: skip
    return out


@njit()
def _target_relative(pos, q, target, scale, body_frame, out):
    for i in range(q.shape[0]):
        d0, d1, d2 = target[i, 0] - pos[i, 0], target[i, 1] - pos[i, 1], target[i, 2] - pos[i, 2]
        if body_frame:
            m = _matrix(q, i)
            r0 = m[0] * d0 + m[3] * d1 + m[6] * d2
            r1 = m[1] * d0 + m[4] * d1 + m[7] * d2
            r2 = m[2] * d0 + m[5] * d1 + m[8] * d2
        else:  # turned about z by -yaw
            yaw = -_yaw(q, i)
            c, s = math.cos(yaw), math.sin(yaw)
            r0, r1, r2 = c * d0 - s * d1, s * d0 + c * d1, d2
        r0, r1, r2 = r0 / scale, r1 / scale, r2 / scale
        out[i, 0] = min(max(r0, -1.0), 1.0)
        out[i, 1] = min(max(r1, -1.0), 1.0)
        out[i, 2] = min(max(r2, -1.0), 1.0)
        out[i, 3] = min(math.sqrt(r0 * r0 + r1 * r1 + r2 * r2), 1.0)


def target_relative_reading(
    position: np.ndarray, attitude: np.ndarray, target: np.ndarray, scale: float, frame: str
) -> np.ndarray:
    """(N, 4) float32 ``[offset (3), distance]`` readings, as ``TargetRelative.read``."""
    n = attitude.shape[0]
    out = np.empty((n, 4), dtype=np.float32)
    if target.shape != (n, 3):  # one target for every env
        target = np.broadcast_to(target, (n, 3))
    _target_relative(
        _f64(position), _f64(attitude), _f64(target), float(scale),
        frame == "body", out,
    )  # fmt: skip
    return out


def _f64(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


__all__ = ["imu_reading", "target_relative_reading"]
