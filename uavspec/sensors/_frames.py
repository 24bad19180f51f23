"""Frame helpers shared by sensors: heading (yaw-only) and body frames."""

from __future__ import annotations

import numpy as np

from uavspec.sim.rotation import quat_to_euler, rotate_by_yaw, world_to_body


def yaw_of(attitude: np.ndarray) -> np.ndarray:
    """(N,) heading [rad] of (N, 4) attitudes (ZYX yaw)."""
    return quat_to_euler(attitude)[:, 2]


def to_frame(v: np.ndarray, attitude: np.ndarray, frame: str) -> np.ndarray:
    """World vectors (N, 3) in the ``heading`` frame (yaw removed) or the full ``body`` frame."""
    if frame == "body":
        return world_to_body(v, attitude)
    return rotate_by_yaw(v, -yaw_of(attitude))
