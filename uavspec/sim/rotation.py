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
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=1)
