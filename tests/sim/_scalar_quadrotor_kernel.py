"""The quadrotor kernel as it was before its lanes were vectorised: one env at a time, state as
tuples of scalars (uavspec commit 99c410a). Kept only as the oracle of
``test_quadrotor_kernel_exact.py``, which asks the vectorised kernel for the same bits."""

from __future__ import annotations

import math

import numpy as np

from uavspec.sim._jit import njit, prange, use_parallel
from uavspec.sim.dynamics._quadrotor_kernel import (
    ATTITUDE_P,
    DRAG_FF_PER_MASS,
    DRAG_LINEAR,
    DRAG_QUADRATIC,
    DRAG_ROTATIONAL,
    GRAVITY,
    HALF_ARM,
    HOVER_THRUST,
    INERTIA,
    K_F,
    KAPPA,
    MASS,
    MAX_ROTOR_SPEED,
    MAX_SPEED_XY,
    MAX_SPEED_Z,
    MAX_THRUST,
    MAX_TILT,
    MIN_LIFT,
    MIN_TILT_COS,
    MODES,
    PLANT_SCALE,
    RATE_D,
    RATE_I,
    RATE_I_LIMIT,
    RATE_P,
    RATE_SCALE,
    REFERENCE_ACCEL,
    REFERENCE_TAU,
    STATE_KEYS,
    TAN_MAX_TILT,
    THROTTLE_RANGE,
    VELOCITY_I,
    VELOCITY_I_LIMIT,
    VELOCITY_P,
    YAW_RATE_SCALE,
)


@njit()
def _rotate(r: tuple, v0: float, v1: float, v2: float) -> tuple:
    """``R v``."""
    return (
        r[0] * v0 + r[1] * v1 + r[2] * v2,
        r[3] * v0 + r[4] * v1 + r[5] * v2,
        r[6] * v0 + r[7] * v1 + r[8] * v2,
    )


@njit()
def _rotate_t(r: tuple, v0: float, v1: float, v2: float) -> tuple:
    """``R^T v``."""
    return (
        r[0] * v0 + r[3] * v1 + r[6] * v2,
        r[1] * v0 + r[4] * v1 + r[7] * v2,
        r[2] * v0 + r[5] * v1 + r[8] * v2,
    )


@njit()
def _cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> tuple:
    return (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


@njit()
def _clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


@njit()
def _drag(p: np.ndarray, r: tuple, a0: float, a1: float, a2: float) -> tuple:
    """World drag (+ sign, opposing) for world air velocity ``a``: ``R (c_l w + c_q |w| w)``."""
    w0, w1, w2 = _rotate_t(r, a0, a1, a2)
    dl, dq = DRAG_LINEAR, DRAG_QUADRATIC
    return _rotate(
        r,
        p[dl] * w0 + p[dq] * abs(w0) * w0,
        p[dl + 1] * w1 + p[dq + 1] * abs(w1) * w1,
        p[dl + 2] * w2 + p[dq + 2] * abs(w2) * w2,
    )


@njit()
def _tilt_rate(r: tuple, z0: float, z1: float, z2: float, kp: float) -> tuple:
    """``k_p R^T (angle axis)`` turning the body z axis onto ``z`` (see ``tilt_rate_setpoint``)."""
    x0, x1, x2 = _cross(r[2], r[5], r[8], z0, z1, z2)
    sin_angle = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    cos_angle = r[2] * z0 + r[5] * z1 + r[8] * z2
    angle = math.atan2(sin_angle, cos_angle)
    scale = angle / max(sin_angle, 1e-9) if sin_angle > 1e-9 else 1.0
    e0, e1, e2 = _rotate_t(r, x0 * scale, x1 * scale, x2 * scale)
    return (kp * e0, kp * e1, kp * e2)


@njit()
def _heading(r: tuple, v0: float, v1: float) -> tuple:
    """Heading-frame (x, y) rotated into the world by the yaw ``ψ = atan2(R_10, R_00)`` of ``R``,
    with ``cos ψ = R_00 / ρ``, ``sin ψ = R_10 / ρ``, ``ρ = hypot(R_00, R_10)`` (``ψ = 0`` at
    ``ρ = 0``, as atan2 gives); equal to the reference's trigonometry to rounding."""
    rho = math.sqrt(r[0] * r[0] + r[3] * r[3])
    if rho > 0.0:
        inv = 1.0 / rho
        c, s = r[0] * inv, r[3] * inv
    else:
        c, s = 1.0, 0.0
    return (c * v0 - s * v1, s * v0 + c * v1)


SERIES_MAX_ANGLE = 0.05
"""Below this rotation per inner step [rad] the half-angle functions use their series."""

# Taylor coefficients in x = θ² of cos(θ/2) and sin(θ/2)/θ: (-1)^n / (4^n (2n)!) and
# (-1)^n / (2^(2n+1) (2n+1)!), n = 1..4 (the constant terms are 1 and 1/2)
_COS_1, _COS_2, _COS_3, _COS_4 = -1.0 / 8.0, 1.0 / 384.0, -1.0 / 46080.0, 1.0 / 10321920.0
_SINC_1, _SINC_2, _SINC_3, _SINC_4 = -1.0 / 48.0, 1.0 / 3840.0, -1.0 / 645120.0, 1.0 / 185794560.0


@njit()
def _half_angle(x: float) -> tuple:
    """``(cos(θ/2), sin(θ/2) / θ)`` of a rotation angle ``θ = sqrt(x)`` [rad], from ``x = θ²``.
    Below ``SERIES_MAX_ANGLE`` both come from their Taylor series in ``x`` to θ⁸ (truncation
    < 1e-20, under rounding; the reference's ``1/2 - θ²/48`` below 1e-4 is its first two
    terms), which saves the square root and the two library calls."""
    if x < SERIES_MAX_ANGLE * SERIES_MAX_ANGLE:
        c = 1.0 + x * (_COS_1 + x * (_COS_2 + x * (_COS_3 + x * _COS_4)))
        k = 0.5 + x * (_SINC_1 + x * (_SINC_2 + x * (_SINC_3 + x * _SINC_4)))
        return c, k
    theta = math.sqrt(x)
    return math.cos(0.5 * theta), math.sin(0.5 * theta) / theta


@njit(inline=True)
def _env_step(
    i: int,
    p: np.ndarray,
    mode: int,
    n_inner: int,
    h: float,
    decay: float,
    action: np.ndarray,
    wind: np.ndarray,
    s_in: tuple,
    s_out: tuple,
    path: np.ndarray,
    scale: np.ndarray,
) -> None:
    """``wind.shape[0]`` steps of ``n_inner`` inner steps each of env ``i``, step ``k`` under the
    air velocity ``wind[k]``: reads row ``i`` of ``s_in``, writes ``s_out`` and the position
    after step ``k`` to ``path[k, i]``. ``scale[i]`` = (mass, thrust) factors of the airframe
    (the plant; the controller keeps the nominal values)."""
    pos, vel, quat, omg, rot, acc, vref, vint, rint = s_in
    px, py, pz = pos[i, 0], pos[i, 1], pos[i, 2]
    vx, vy, vz = vel[i, 0], vel[i, 1], vel[i, 2]
    qw, qx, qy, qz = quat[i, 0], quat[i, 1], quat[i, 2], quat[i, 3]
    wx, wy, wz = omg[i, 0], omg[i, 1], omg[i, 2]
    o0, o1, o2, o3 = rot[i, 0], rot[i, 1], rot[i, 2], rot[i, 3]
    ax, ay, az = acc[i, 0], acc[i, 1], acc[i, 2]
    rx, ry, rz = vref[i, 0], vref[i, 1], vref[i, 2]
    ix, iy, iz = vint[i, 0], vint[i, 1], vint[i, 2]
    jx, jy, jz = rint[i, 0], rint[i, 1], rint[i, 2]
    u0 = _clip(action[i, 0], -1.0, 1.0)
    u1 = _clip(action[i, 1], -1.0, 1.0)
    u2 = _clip(action[i, 2], -1.0, 1.0)
    u3 = _clip(action[i, 3], -1.0, 1.0)
    # attitude mode: the thrust axis asked for in the heading frame (held over the inner steps)
    roll, pitch = u1 * p[MAX_TILT], u2 * p[MAX_TILT]
    h0 = math.cos(roll) * math.sin(pitch)
    h1 = -math.sin(roll)
    h2 = math.cos(roll) * math.cos(pitch)
    ine = INERTIA
    # per-step constants, hoisted (reciprocals: products instead of divisions, ~1 ulp apart)
    inv_j0, inv_j1, inv_j2 = 1.0 / p[ine], 1.0 / p[ine + 1], 1.0 / p[ine + 2]
    inv_kf = 1.0 / p[K_F]
    arm_share = 0.25 / p[HALF_ARM]
    yaw_share = -0.25 / p[KAPPA]
    mass_scale, thrust_scale = scale[i, 0], scale[i, 1]
    step = h / (p[MASS] * mass_scale)
    weight = p[HOVER_THRUST] * mass_scale
    kf = p[K_F] * thrust_scale
    for j in range(wind.shape[0]):
        gx, gy, gz = wind[j, i, 0], wind[j, i, 1], wind[j, i, 2]
        for _ in range(n_inner):
            r = (
                1 - 2 * (qy * qy + qz * qz),
                2 * (qx * qy - qw * qz),
                2 * (qx * qz + qw * qy),
                2 * (qx * qy + qw * qz),
                1 - 2 * (qx * qx + qz * qz),
                2 * (qy * qz - qw * qx),
                2 * (qx * qz - qw * qy),
                2 * (qy * qz + qw * qx),
                1 - 2 * (qx * qx + qy * qy),
            )
            # --- controller: rotor speed commands c0..c3 ---------------------------------
            if mode == 3:
                c0 = 0.5 * (u0 + 1.0) * p[MAX_ROTOR_SPEED]
                c1 = 0.5 * (u1 + 1.0) * p[MAX_ROTOR_SPEED]
                c2 = 0.5 * (u2 + 1.0) * p[MAX_ROTOR_SPEED]
                c3 = 0.5 * (u3 + 1.0) * p[MAX_ROTOR_SPEED]
            else:
                if mode == 1:  # velocity
                    sx, sy = u0 * p[MAX_SPEED_XY], u1 * p[MAX_SPEED_XY]
                    norm = math.sqrt(sx * sx + sy * sy)
                    k = min(norm, p[MAX_SPEED_XY]) / max(norm, 1e-12)
                    sx, sy = _heading(r, sx * k, sy * k)
                    sz = u2 * p[MAX_SPEED_Z]
                    tau = p[REFERENCE_TAU]
                    if tau == 0.0:
                        rx, ry, rz, bx, by, bz = sx, sy, sz, 0.0, 0.0, 0.0
                    else:
                        t = max(tau, h)
                        bx, by, bz = (sx - rx) / t, (sy - ry) / t, (sz - rz) / t
                        norm = math.sqrt(bx * bx + by * by + bz * bz)
                        k = min(norm, p[REFERENCE_ACCEL]) / max(norm, 1e-12)
                        bx, by, bz = bx * k, by * k, bz * k
                        rx, ry, rz = rx + bx * h, ry + by * h, rz + bz * h
                    vp, vi, lim = VELOCITY_P, VELOCITY_I, p[VELOCITY_I_LIMIT]
                    ex, ey, ez = rx - vx, ry - vy, rz - vz
                    ix = _clip(ix + p[vi] * ex * h, -lim, lim)
                    iy = _clip(iy + p[vi + 1] * ey * h, -lim, lim)
                    iz = _clip(iz + p[vi + 2] * ez * h, -lim, lim)
                    dx, dy, dz = _drag(p, r, vx, vy, vz)
                    ff = p[DRAG_FF_PER_MASS]
                    fx = p[vp] * ex + ix + bx + ff * dx
                    fy = p[vp + 1] * ey + iy + by + ff * dy
                    fz = max(p[vp + 2] * ez + iz + bz + ff * dz + p[GRAVITY], p[MIN_LIFT])
                    norm = math.sqrt(fx * fx + fy * fy)
                    k = min(norm, fz * p[TAN_MAX_TILT]) / max(norm, 1e-12)
                    fx, fy = fx * k, fy * k
                    norm = math.sqrt(fx * fx + fy * fy + fz * fz)
                    sp0, sp1, sp2 = _tilt_rate(r, fx / norm, fy / norm, fz / norm, p[ATTITUDE_P])
                    collective = p[MASS] * max(fx * r[2] + fy * r[5] + fz * r[8], 0.0)
                else:
                    cos_tilt = max(r[8], p[MIN_TILT_COS])
                    collective = p[HOVER_THRUST] * (1.0 + u0 * p[THROTTLE_RANGE]) / cos_tilt
                    if mode == 0:  # attitude
                        z0, z1 = _heading(r, h0, h1)
                        sp0, sp1, sp2 = _tilt_rate(r, z0, z1, h2, p[ATTITUDE_P])
                    else:  # rates
                        rs = RATE_SCALE
                        sp0, sp1, sp2 = u1 * p[rs], u2 * p[rs + 1], u3 * p[rs + 2]
                if mode != 2:
                    yaw_rate = u3 * p[YAW_RATE_SCALE]
                    sp0 = sp0 + r[6] * yaw_rate
                    sp1 = sp1 + r[7] * yaw_rate
                    sp2 = sp2 + r[8] * yaw_rate
                # rate loop and torque command
                kp, ki, kd, lim = RATE_P, RATE_I, RATE_D, p[RATE_I_LIMIT]
                ex, ey, ez = sp0 - wx, sp1 - wy, sp2 - wz
                jx = _clip(jx + p[ki] * ex * h, -lim, lim)
                jy = _clip(jy + p[ki + 1] * ey * h, -lim, lim)
                jz = _clip(jz + p[ki + 2] * ez * h, -lim, lim)
                al0 = p[kp] * ex + jx - p[kd] * ax
                al1 = p[kp + 1] * ey + jy - p[kd + 1] * ay
                al2 = p[kp + 2] * ez + jz - p[kd + 2] * az
                g0, g1, g2 = _cross(wx, wy, wz, p[ine] * wx, p[ine + 1] * wy, p[ine + 2] * wz)
                tx = p[ine] * al0 + g0
                ty = p[ine + 1] * al1 + g1
                tz = p[ine + 2] * al2 + g2
                # mixer (allocate): rotors 0, 1 spin +1, rotors 2, 3 spin -1
                cq, tq_x, tq_y = 0.25 * collective, arm_share * tx, arm_share * ty
                b0 = cq + tq_x * -1.0 - tq_y * 1.0
                b1 = cq + tq_x * 1.0 - tq_y * -1.0
                b2 = cq + tq_x * 1.0 - tq_y * 1.0
                b3 = cq + tq_x * -1.0 - tq_y * -1.0
                top = p[MAX_THRUST]
                room_pos = min(min(top - b0, top - b1), min(b2, b3))
                room_neg = min(min(b0, b1), min(top - b2, top - b3))
                yaw = _clip(yaw_share * tz, -max(room_neg, 0.0), max(room_pos, 0.0))
                c0 = math.sqrt(_clip(b0 + yaw, 0.0, top) * inv_kf)
                c1 = math.sqrt(_clip(b1 + yaw, 0.0, top) * inv_kf)
                c2 = math.sqrt(_clip(b2 - yaw, 0.0, top) * inv_kf)
                c3 = math.sqrt(_clip(b3 - yaw, 0.0, top) * inv_kf)
            # --- rotors: motor lag, thrusts, wrench ------------------------------------------
            o0 = c0 + (o0 - c0) * decay
            o1 = c1 + (o1 - c1) * decay
            o2 = c2 + (o2 - c2) * decay
            o3 = c3 + (o3 - c3) * decay
            t0, t1, t2, t3 = kf * (o0 * o0), kf * (o1 * o1), kf * (o2 * o2), kf * (o3 * o3)
            collective = t0 + t1 + t2 + t3
            d, kappa = p[HALF_ARM], p[KAPPA]
            tx = -d * t0 + d * t1 + d * t2 - d * t3
            ty = -d * t0 + d * t1 - d * t2 + d * t3
            tz = -kappa * t0 - kappa * t1 + kappa * t2 + kappa * t3
            # --- forces, torques, rigid body -------------------------------------------------
            dx, dy, dz = _drag(p, r, vx - gx, vy - gy, vz - gz)
            fx = r[2] * collective - dx
            fy = r[5] * collective - dy
            fz = r[8] * collective - dz - weight
            dr = DRAG_ROTATIONAL
            tx, ty, tz = tx - p[dr] * wx, ty - p[dr + 1] * wy, tz - p[dr + 2] * wz
            vx, vy, vz = vx + fx * step, vy + fy * step, vz + fz * step
            g0, g1, g2 = _cross(wx, wy, wz, p[ine] * wx, p[ine + 1] * wy, p[ine + 2] * wz)
            ax = (tx - g0) * inv_j0
            ay = (ty - g1) * inv_j1
            az = (tz - g2) * inv_j2
            wx, wy, wz = wx + ax * h, wy + ay * h, wz + az * h
            px, py, pz = px + vx * h, py + vy * h, pz + vz * h
            # q' = normalize(q ⊗ exp(ω h / 2))
            e0, e1, e2 = wx * h, wy * h, wz * h
            dw, k = _half_angle(e0 * e0 + e1 * e1 + e2 * e2)
            dx, dy, dz = e0 * k, e1 * k, e2 * k
            nw = qw * dw - qx * dx - qy * dy - qz * dz
            nx = qw * dx + qx * dw + qy * dz - qz * dy
            ny = qw * dy - qx * dz + qy * dw + qz * dx
            nz = qw * dz + qx * dy - qy * dx + qz * dw
            inv = 1.0 / math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
            qw, qx, qy, qz = nw * inv, nx * inv, ny * inv, nz * inv
        path[j, i, 0], path[j, i, 1], path[j, i, 2] = px, py, pz
    pos, vel, quat, omg, rot, acc, vref, vint, rint = s_out
    pos[i, 0], pos[i, 1], pos[i, 2] = px, py, pz
    vel[i, 0], vel[i, 1], vel[i, 2] = vx, vy, vz
    quat[i, 0], quat[i, 1], quat[i, 2], quat[i, 3] = qw, qx, qy, qz
    omg[i, 0], omg[i, 1], omg[i, 2] = wx, wy, wz
    rot[i, 0], rot[i, 1], rot[i, 2], rot[i, 3] = o0, o1, o2, o3
    acc[i, 0], acc[i, 1], acc[i, 2] = ax, ay, az
    vref[i, 0], vref[i, 1], vref[i, 2] = rx, ry, rz
    vint[i, 0], vint[i, 1], vint[i, 2] = ix, iy, iz
    rint[i, 0], rint[i, 1], rint[i, 2] = jx, jy, jz


@njit()
def _step_serial(p, mode, n_inner, h, decay, action, wind, s_in, s_out, path, scale):
    for i in range(action.shape[0]):
        _env_step(i, p, mode, n_inner, h, decay, action, wind, s_in, s_out, path, scale)


# numba's inlining breaks a prange body that writes through a tuple of arrays: a plain call
_env_step_call = njit()(getattr(_env_step, "py_func", _env_step))


@njit(parallel=True)
def _step_parallel(p, mode, n_inner, h, decay, action, wind, s_in, s_out, path, scale):
    for i in prange(action.shape[0]):
        _env_step_call(i, p, mode, n_inner, h, decay, action, wind, s_in, s_out, path, scale)


def quadrotor_step(
    params: np.ndarray,
    mode: str,
    state: dict[str, np.ndarray],
    action: np.ndarray,
    wind: np.ndarray,
    n_inner: int,
    h: float,
    motor_decay: float,
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """A new state dict after ``n_inner`` inner steps of ``h`` s (inputs are not modified) and
    the path: the positions (R, N, 3) after each of the ``R`` steps.
    ``motor_decay = exp(-h / motor_time_constant)``, the rotor lag factor of one inner step.
    ``wind`` is (N, 3) (or broadcasts to it), or (R, N, 3) for ``R`` consecutive steps of
    ``n_inner`` inner steps, step ``k`` under ``wind[k]`` (the same numbers as ``R`` calls)."""
    s_in = tuple(np.ascontiguousarray(state[k], dtype=np.float64) for k in STATE_KEYS)
    s_out = tuple(np.empty_like(a) for a in s_in)
    action = np.ascontiguousarray(action, dtype=np.float64)
    n = action.shape[0]
    shape = wind.shape if np.ndim(wind) == 3 else (1, n, 3)
    wind = np.ascontiguousarray(np.broadcast_to(wind, shape), dtype=np.float64)
    path = np.empty((shape[0], n, 3))
    scale = state.get(PLANT_SCALE)
    scale = np.ones((n, 2)) if scale is None else np.ascontiguousarray(scale, dtype=np.float64)
    kernel = _step_parallel if use_parallel(n) else _step_serial
    args = (action, wind, s_in, s_out, path, scale)
    kernel(params, MODES.index(mode), n_inner, h, motor_decay, *args)
    out = dict(zip(STATE_KEYS, s_out, strict=True))
    if PLANT_SCALE in state:
        out[PLANT_SCALE] = state[PLANT_SCALE]
    return out, path
