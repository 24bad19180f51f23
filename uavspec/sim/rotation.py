"""Batched rotation helpers. Quaternions are (w, x, y, z), body -> world; angles in radians."""

from __future__ import annotations

import numpy as np


def quat_from_yaw(yaw: np.ndarray) -> np.ndarray:
    """(N,) yaw -> (N, 4) quaternion of a pure rotation about +z."""
    half = 0.5 * np.asarray(yaw, dtype=np.float64)
    q = np.zeros((half.shape[0], 4))
    q[:, 0] = np.cos(half)
    q[:, 3] = np.sin(half)
    return q


def rotate_by_yaw(v: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Rotate (N, 3) vectors about +z by (N,) yaw (heading frame -> world)."""
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.empty_like(v, dtype=np.float64)
    out[:, 0] = c * v[:, 0] - s * v[:, 1]
    out[:, 1] = s * v[:, 0] + c * v[:, 1]
    out[:, 2] = v[:, 2]
    return out


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """(N, 4) unit quaternions -> (N, 3, 3) rotation matrices (body -> world)."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    m = np.empty((q.shape[0], 3, 3))
    m[:, 0, 0] = 1 - 2 * (y * y + z * z)
    m[:, 0, 1] = 2 * (x * y - w * z)
    m[:, 0, 2] = 2 * (x * z + w * y)
    m[:, 1, 0] = 2 * (x * y + w * z)
    m[:, 1, 1] = 1 - 2 * (x * x + z * z)
    m[:, 1, 2] = 2 * (y * z - w * x)
    m[:, 2, 0] = 2 * (x * z - w * y)
    m[:, 2, 1] = 2 * (y * z + w * x)
    m[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def world_to_body(v: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Express (N, 3) world vectors in the body frame of (N, 4) attitudes."""
    return np.einsum("nji,nj->ni", quat_to_matrix(q), v)


def body_to_world(v: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Express (N, 3) body vectors in the world frame."""
    return np.einsum("nij,nj->ni", quat_to_matrix(q), v)


def quat_to_euler(q: np.ndarray) -> np.ndarray:
    """(N, 4) -> (N, 3) roll, pitch, yaw (ZYX convention) in radians."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return np.stack([roll, pitch, quat_yaw(q)], axis=1)


def quat_yaw(q: np.ndarray) -> np.ndarray:
    """(N, 4) -> (N,) yaw [rad] alone, the third angle of :func:`quat_to_euler`."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def heading(v: np.ndarray) -> np.ndarray:
    """(N,) heading ``atan2(v_y, v_x)`` [rad] of (N, >= 2) vectors.

    The components are copied out first: numpy's SIMD ``arctan2`` falls back to the C
    library's, whose last bits differ, when its output lands within the byte span of a
    strided input, and where it lands is up to the allocator, so columns of a wider array
    would give numbers that differ from run to run."""
    return np.arctan2(v[:, 1].copy(), v[:, 0].copy())


def quat_from_euler(euler: np.ndarray) -> np.ndarray:
    """(N, 3) roll, pitch, yaw (ZYX: q = q_z(yaw) q_y(pitch) q_x(roll)) -> (N, 4) unit quaternion.

    Inverse of :func:`quat_to_euler` for pitch in (-pi/2, pi/2).
    """
    half = 0.5 * np.asarray(euler, dtype=np.float64)
    cr, sr = np.cos(half[:, 0]), np.sin(half[:, 0])
    cp, sp = np.cos(half[:, 1]), np.sin(half[:, 1])
    cy, sy = np.cos(half[:, 2]), np.sin(half[:, 2])
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=1,
    )


def quat_multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product ``p ⊗ q`` of (N, 4) quaternions (rotate by ``q`` first, then ``p``)."""
    pw, px, py, pz = p[:, 0], p[:, 1], p[:, 2], p[:, 3]
    qw, qx, qy, qz = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=1,
    )


def quat_conjugate(q: np.ndarray) -> np.ndarray:
    """(N, 4) conjugate (the inverse of a unit quaternion): world -> body."""
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_normalize(q: np.ndarray) -> np.ndarray:
    """(N, 4) quaternions scaled to unit norm (sign kept, so trajectories stay continuous)."""
    norm = np.sqrt(q[:, 0] ** 2 + q[:, 1] ** 2 + q[:, 2] ** 2 + q[:, 3] ** 2)
    return q / norm[:, None]


def quat_from_rotvec(rotvec: np.ndarray) -> np.ndarray:
    """(N, 3) rotation vectors (axis * angle [rad]) -> (N, 4) unit quaternions.

    q = (cos(θ/2), sin(θ/2) r/θ) with θ = |r|; sin(θ/2)/θ uses its Taylor series below 1e-4 rad.
    """
    r = np.asarray(rotvec, dtype=np.float64)
    theta = np.sqrt(r[:, 0] ** 2 + r[:, 1] ** 2 + r[:, 2] ** 2)
    small = theta < 1e-4
    safe = np.where(small, 1.0, theta)
    scale = np.where(small, 0.5 - theta**2 / 48.0, np.sin(0.5 * safe) / safe)
    return np.concatenate([np.cos(0.5 * theta)[:, None], r * scale[:, None]], axis=1)


def quat_integrate(q: np.ndarray, omega_body: np.ndarray, dt: float) -> np.ndarray:
    """Attitude after ``dt`` s at constant body rate: ``q' = normalize(q ⊗ exp(ω dt / 2))``.

    ``omega_body`` (N, 3) rad/s in the body frame. Exact for a constant rate; renormalised so
    rounding errors never accumulate.
    """
    return quat_normalize(quat_multiply(q, quat_from_rotvec(omega_body * dt)))


def rotate(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m @ v`` for (N, 3, 3) matrices and (N, 3) vectors, element-wise (same bits for any N)."""
    return m[:, :, 0] * v[:, 0:1] + m[:, :, 1] * v[:, 1:2] + m[:, :, 2] * v[:, 2:3]


def rotate_transposed(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m.T @ v`` for (N, 3, 3) matrices and (N, 3) vectors, element-wise."""
    return m[:, 0, :] * v[:, 0:1] + m[:, 1, :] * v[:, 1:2] + m[:, 2, :] * v[:, 2:3]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (N, 3) arrays (element-wise, cheaper than ``np.cross``)."""
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )
