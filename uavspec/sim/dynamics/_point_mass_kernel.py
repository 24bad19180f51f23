"""Compiled point-mass steps (numba): every physics step of a decision in one call, one env at
a time. The arithmetic is :meth:`uavspec.sim.dynamics.point_mass.PointMass.step`'s, term by
term and in its order (no fused multiply-adds, numpy's ``mod``), so the numbers are the numpy
reference's to the last bit."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit

TWO_PI = 2 * np.pi


@njit()
def _numpy_mod(x: float, m: float) -> float:
    """``np.mod(x, m)`` for ``m > 0`` (numpy's float remainder: fmod, then moved to the sign of
    ``m``; an exact zero is +0)."""
    r = x if -m < x < m else np.fmod(x, m)  # fmod(x, m) is x itself for |x| < m
    if r != 0.0:
        if r < 0.0:
            r += m
    else:
        r = 0.0
    return r


@njit()
def point_mass_path(
    position: np.ndarray,
    velocity: np.ndarray,
    yaw: np.ndarray,
    action: np.ndarray,
    winds: np.ndarray,
    dt: float,
    heading: bool,
    velocity_control: bool,
    max_accel: float,
    max_speed: float,
    gain: float,
    drag_per_mass: float,
    gravity: float,
    yaw_rate_scale: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``winds.shape[0]`` steps of ``dt`` under a held ``action`` (N, 4); returns the new
    position, velocity (N, 3), yaw, yaw rate (N,) and the path (R, N, 3) after each step.
    ``gravity`` is subtracted from the vertical acceleration (0 with gravity compensation)."""
    n, steps = position.shape[0], winds.shape[0]
    p_out = np.empty((n, 3))
    v_out = np.empty((n, 3))
    yaw_out = np.empty(n)
    rate_out = np.empty(n)
    path = np.empty((steps, n, 3))
    for i in range(n):
        p0, p1, p2 = position[i, 0], position[i, 1], position[i, 2]
        v0, v1, v2 = velocity[i, 0], velocity[i, 1], velocity[i, 2]
        psi = yaw[i]
        rate = action[i, 3] * yaw_rate_scale
        for k in range(steps):
            c0, c1, c2 = action[i, 0], action[i, 1], action[i, 2]
            if heading:
                c, s = math.cos(psi), math.sin(psi)
                c0, c1 = c * action[i, 0] - s * action[i, 1], s * action[i, 0] + c * action[i, 1]
            if velocity_control:
                a0 = gain * (c0 * max_speed - v0)
                a1 = gain * (c1 * max_speed - v1)
                a2 = gain * (c2 * max_speed - v2)
                norm = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
                f = min(1.0, max_accel / max(norm, 1e-12))
                a0, a1, a2 = a0 * f, a1 * f, a2 * f
            else:
                a0, a1, a2 = c0 * max_accel, c1 * max_accel, c2 * max_accel
            w0, w1, w2 = v0 - winds[k, i, 0], v1 - winds[k, i, 1], v2 - winds[k, i, 2]
            q = drag_per_mass * math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
            a0, a1, a2 = a0 - q * w0, a1 - q * w1, a2 - q * w2
            if gravity != 0.0:
                a2 = a2 - gravity
            v0, v1, v2 = v0 + a0 * dt, v1 + a1 * dt, v2 + a2 * dt
            p0, p1, p2 = p0 + v0 * dt, p1 + v1 * dt, p2 + v2 * dt
            psi = _numpy_mod(psi + rate * dt + np.pi, TWO_PI) - np.pi
            path[k, i, 0], path[k, i, 1], path[k, i, 2] = p0, p1, p2
        p_out[i, 0], p_out[i, 1], p_out[i, 2] = p0, p1, p2
        v_out[i, 0], v_out[i, 1], v_out[i, 2] = v0, v1, v2
        yaw_out[i] = psi
        rate_out[i] = rate
    return p_out, v_out, yaw_out, rate_out, path


@njit()
def point_mass_attitude(yaw: np.ndarray, yaw_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, 4) quaternions of pure yaw rotations, ``(cos(yaw / 2), 0, 0, sin(yaw / 2))``
    (:func:`~uavspec.sim.rotation.quat_from_yaw`), and (N, 3) body rates ``(0, 0, yaw_rate)``."""
    n = yaw.shape[0]
    q = np.zeros((n, 4))
    omega = np.zeros((n, 3))
    for i in range(n):
        half = 0.5 * yaw[i]
        q[i, 0] = math.cos(half)
        q[i, 3] = math.sin(half)
        omega[i, 2] = yaw_rate[i]
    return q, omega


@njit()
def point_mass_attitude_rows(
    yaw: np.ndarray, yaw_rate: np.ndarray, attitude: np.ndarray, omega: np.ndarray, rows: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Copies of ``attitude`` (N, 4) and ``omega`` (N, 3) with the ``rows`` (M,) int those of
    :func:`point_mass_attitude` of ``yaw`` and ``yaw_rate`` (N,)."""
    q = attitude.copy()
    w = omega.copy()
    for i in rows:
        half = 0.5 * yaw[i]
        q[i, 0] = math.cos(half)
        q[i, 1] = 0.0
        q[i, 2] = 0.0
        q[i, 3] = math.sin(half)
        w[i, 0] = 0.0
        w[i, 1] = 0.0
        w[i, 2] = yaw_rate[i]
    return q, w
