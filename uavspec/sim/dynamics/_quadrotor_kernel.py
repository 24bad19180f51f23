"""Compiled quadrotor step: every inner step of every env in one call (numba), the envs in
blocks of ``B`` SIMD lanes.

The same equations, in the same floating-point order, as the numpy reference in
:mod:`uavspec.sim.dynamics.quadrotor` (controller :mod:`~uavspec.sim.dynamics._pid`, rotors
:mod:`~uavspec.sim.dynamics._rotors`, integrator :mod:`~uavspec.sim.dynamics._rigid_body`);
only the transcendental functions come from another library and a few divisions by per-step
constants are products with their reciprocals, so results agree to ~1e-12.
Each env is computed on its own from its own row, so results do not depend on N (nor on the
block an env falls in, nor on threads).

Layout (structure of arrays): a block copies its envs' state and inputs into one scratch
vector ``s`` of ``N_ROWS * B`` float64, lane ``l`` of row ``X`` at ``s[X * B + l]`` (the row
names are module constants: one base pointer and constant offsets, so LLVM sees that the rows
do not overlap). An inner step is a few loops over the lanes (loop fission): those of pure
arithmetic, square roots and selects LLVM vectorises (4 or 8 float64 per AVX register);
between them scalar loops make the C library calls on the same arguments as before (the atan2
of the tilt error; cos and sin of the rare rotations per inner step of ``SERIES_MAX_ANGLE`` or
more, whose series the vector loop computed for every lane). The control mode and whether the
velocity reference is smoothed are compile-time constants of each compiled variant
(:func:`_kernel`), so the loops do not branch on them; the parameters are a tuple of values
(``to_fixed_tuple``), not loads. A short last block runs ``m`` lanes rounded up to
``LANE_ROUND``, the extra lanes copies of its first env (finite values, never copied out).
The results equal those of the scalar kernel this replaced (one env at a time, state as
tuples of scalars) bit for bit: ``tests/sim/test_quadrotor_kernel_exact.py``. No fastmath.

Vectors within a lane are tuples of scalars; the rotation matrix ``R`` is a 9-tuple, row-major.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from uavspec.sim._jit import c_atan2, c_cos, c_sin, njit, prange, sqrt, to_fixed_tuple, use_parallel
from uavspec.sim.dynamics._parameters import KernelParameters, Vec3

MODES = ("attitude", "velocity", "rates", "motors")
"""Control modes by kernel code (the index)."""


@dataclass(frozen=True)
class QuadrotorParameters(KernelParameters):
    """The kernel's constants, computed from a ``QuadrotorConfig`` as the reference does
    (:func:`uavspec.sim.dynamics.quadrotor.kernel_parameters`); field order is index order."""

    mass: float  # [kg]
    gravity: float  # [m/s^2]
    hover_thrust: float  # m g [N]
    k_f: float  # thrust coefficient [N s^2/rad^2]
    kappa: float  # k_m / k_f [m]
    half_arm: float  # arm length / sqrt(2) [m]
    max_thrust: float  # one rotor at full speed [N]
    max_rotor_speed: float  # [rad/s]
    throttle_range: float  # [-]
    max_tilt: float  # [rad]
    tan_max_tilt: float  # [-]
    yaw_rate_scale: float  # heading rate at command 1 [rad/s]
    max_speed_xy: float  # [m/s]
    max_speed_z: float  # [m/s]
    min_lift: float  # least upward specific thrust [m/s^2]
    reference_tau: float  # [s]
    reference_accel: float  # [m/s^2]
    velocity_i_limit: float  # [m/s^2]
    drag_ff_per_mass: float  # drag feed-forward / mass [1/kg]
    attitude_p: float  # [(rad/s)/rad]
    rate_i_limit: float  # [rad/s^2]
    min_tilt_cos: float  # [-]
    inertia: Vec3  # [kg m^2]
    drag_linear: Vec3  # [N s/m]
    drag_quadratic: Vec3  # [N s^2/m^2]
    drag_rotational: Vec3  # [N m s/rad]
    rate_scale: Vec3  # body rates at command 1 (rates control) [rad/s]
    velocity_p: Vec3  # velocity loop P gains
    velocity_i: Vec3  # velocity loop I gains
    rate_p: Vec3  # rate loop P gains
    rate_i: Vec3  # rate loop I gains
    rate_d: Vec3  # rate loop D gains


_AT = QuadrotorParameters.offsets()
# Indices into the packed vector (a Vec3 field's x; y and z follow).
MASS = _AT["mass"]
GRAVITY = _AT["gravity"]
HOVER_THRUST = _AT["hover_thrust"]
K_F = _AT["k_f"]
KAPPA = _AT["kappa"]
HALF_ARM = _AT["half_arm"]
MAX_THRUST = _AT["max_thrust"]
MAX_ROTOR_SPEED = _AT["max_rotor_speed"]
THROTTLE_RANGE = _AT["throttle_range"]
MAX_TILT = _AT["max_tilt"]
TAN_MAX_TILT = _AT["tan_max_tilt"]
YAW_RATE_SCALE = _AT["yaw_rate_scale"]
MAX_SPEED_XY = _AT["max_speed_xy"]
MAX_SPEED_Z = _AT["max_speed_z"]
MIN_LIFT = _AT["min_lift"]
REFERENCE_TAU = _AT["reference_tau"]
REFERENCE_ACCEL = _AT["reference_accel"]
VELOCITY_I_LIMIT = _AT["velocity_i_limit"]
DRAG_FF_PER_MASS = _AT["drag_ff_per_mass"]
ATTITUDE_P = _AT["attitude_p"]
RATE_I_LIMIT = _AT["rate_i_limit"]
MIN_TILT_COS = _AT["min_tilt_cos"]
INERTIA = _AT["inertia"]
DRAG_LINEAR = _AT["drag_linear"]
DRAG_QUADRATIC = _AT["drag_quadratic"]
DRAG_ROTATIONAL = _AT["drag_rotational"]
RATE_SCALE = _AT["rate_scale"]
VELOCITY_P = _AT["velocity_p"]
VELOCITY_I = _AT["velocity_i"]
RATE_P = _AT["rate_p"]
RATE_I = _AT["rate_i"]
RATE_D = _AT["rate_d"]
N_PARAMETERS = QuadrotorParameters.size()


B = 64
"""Envs per block: the lanes that each lane loop runs over (numba compiles the constant in)."""

LANE_ROUND = 4
"""A short last block runs its ``m`` envs rounded up to a multiple of this many lanes (the
float64 of one 256-bit register, LLVM's choice on AVX2 and AVX-512 machines), so that a small
batch does not pay for ``B`` lanes."""

# Rows of a block's scratch vector ``s`` (N_ROWS * B float64): lane ``l`` of row ``X`` is
# ``s[X * B + l]``. First the state, in STATE_KEYS order (29 rows),
PX, PY, PZ, VX, VY, VZ, QW, QX, QY, QZ, WX, WY, WZ = range(13)
O0, O1, O2, O3, AX, AY, AZ, RX, RY, RZ, IX, IY, IZ, JX, JY, JZ = range(13, 29)
# then each env's inputs for the call: the clipped action, the thrust axis asked for in the
# heading frame (attitude mode), the plant's h / mass, weight and thrust coefficient; the wind
# of the current step,
U0, U1, U2, U3, H0, H1, H2, STEP, WEIGHT, KF, GX, GY, GZ = range(29, 42)
# and the intermediates that cross from one lane loop to the next within an inner step: R
# (9 rows, row-major), the collective thrust command, the tilt error ẑ_b × z (3 rows), the
# sine, cosine and angle of the tilt, θ² of the rotation and its cos(θ/2), sin(θ/2)/θ.
R0 = 42
COLLECTIVE = 51
TILT_X = 52
TILT_SIN, TILT_COS, TILT_ANGLE, THETA_SQ, HALF_COS, HALF_SINC = range(55, 61)
N_ROWS = 61


@njit(inline=True)
def _rotate(r: tuple, v0: float, v1: float, v2: float) -> tuple:
    """``R v``."""
    return (
        r[0] * v0 + r[1] * v1 + r[2] * v2,
        r[3] * v0 + r[4] * v1 + r[5] * v2,
        r[6] * v0 + r[7] * v1 + r[8] * v2,
    )


@njit(inline=True)
def _rotate_t(r: tuple, v0: float, v1: float, v2: float) -> tuple:
    """``R^T v``."""
    return (
        r[0] * v0 + r[3] * v1 + r[6] * v2,
        r[1] * v0 + r[4] * v1 + r[7] * v2,
        r[2] * v0 + r[5] * v1 + r[8] * v2,
    )


@njit(inline=True)
def _cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> tuple:
    return (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


@njit(inline=True)
def _clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


@njit(inline=True)
def _matrix(q: tuple) -> tuple:
    """``R`` (row-major 9-tuple) of the unit quaternion ``q = (w, x, y, z)``."""
    qw, qx, qy, qz = q
    return (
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


@njit(inline=True)
def _drag(p: tuple, r: tuple, a0: float, a1: float, a2: float) -> tuple:
    """World drag (+ sign, opposing) for world air velocity ``a``: ``R (c_l w + c_q |w| w)``."""
    w0, w1, w2 = _rotate_t(r, a0, a1, a2)
    dl, dq = DRAG_LINEAR, DRAG_QUADRATIC
    return _rotate(
        r,
        p[dl] * w0 + p[dq] * abs(w0) * w0,
        p[dl + 1] * w1 + p[dq + 1] * abs(w1) * w1,
        p[dl + 2] * w2 + p[dq + 2] * abs(w2) * w2,
    )


@njit(inline=True)
def _tilt_error(r: tuple, z0: float, z1: float, z2: float) -> tuple:
    """``(x, sin, cos)`` of turning the body z axis onto ``z``: ``x = ẑ_b × z`` (3 entries),
    ``sin = |x|``, ``cos = ẑ_b · z``; the angle is ``atan2(sin, cos)``."""
    x0, x1, x2 = _cross(r[2], r[5], r[8], z0, z1, z2)
    sin_angle = sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    cos_angle = r[2] * z0 + r[5] * z1 + r[8] * z2
    return x0, x1, x2, sin_angle, cos_angle


@njit(inline=True)
def _tilt_rate(
    r: tuple, x0: float, x1: float, x2: float, sin_angle: float, angle: float, kp: float
) -> tuple:
    """``k_p R^T (angle axis)`` from :func:`_tilt_error`'s terms (see ``tilt_rate_setpoint``)."""
    scale = angle / max(sin_angle, 1e-9) if sin_angle > 1e-9 else 1.0
    e0, e1, e2 = _rotate_t(r, x0 * scale, x1 * scale, x2 * scale)
    return (kp * e0, kp * e1, kp * e2)


@njit(inline=True)
def _heading(r: tuple, v0: float, v1: float) -> tuple:
    """Heading-frame (x, y) rotated into the world by the yaw ``ψ = atan2(R_10, R_00)`` of ``R``,
    with ``cos ψ = R_00 / ρ``, ``sin ψ = R_10 / ρ``, ``ρ = hypot(R_00, R_10)`` (``ψ = 0`` at
    ``ρ = 0``, as atan2 gives); equal to the reference's trigonometry to rounding."""
    rho = sqrt(r[0] * r[0] + r[3] * r[3])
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


@njit(inline=True)
def _half_angle_series(x: float) -> tuple:
    """``(cos(θ/2), sin(θ/2) / θ)`` of a rotation angle ``θ = sqrt(x)`` [rad] from their Taylor
    series in ``x = θ²`` to θ⁸: below ``SERIES_MAX_ANGLE`` the truncation is < 1e-20, under
    rounding (the reference's ``1/2 - θ²/48`` below 1e-4 is its first two terms); larger
    angles take :func:`_half_angle_exact`."""
    c = 1.0 + x * (_COS_1 + x * (_COS_2 + x * (_COS_3 + x * _COS_4)))
    k = 0.5 + x * (_SINC_1 + x * (_SINC_2 + x * (_SINC_3 + x * _SINC_4)))
    return c, k


@njit(inline=True)
def _half_angle_exact(x: float) -> tuple:
    """``(cos(θ/2), sin(θ/2) / θ)`` of ``θ = sqrt(x)`` from the C library."""
    theta = sqrt(x)
    return c_cos(0.5 * theta), c_sin(0.5 * theta) / theta


@njit(inline=True)
def _get3(s: np.ndarray, row: int, lane: int) -> tuple:
    """Lane ``lane`` of rows ``row .. row + 2``. (A plain call, which LLVM inlines: numba's own
    inlining of a function of an array adds reference counts that keep a loop scalar.)"""
    return s[row * B + lane], s[(row + 1) * B + lane], s[(row + 2) * B + lane]


@njit(inline=True)
def _get4(s: np.ndarray, row: int, lane: int) -> tuple:
    return (
        s[row * B + lane],
        s[(row + 1) * B + lane],
        s[(row + 2) * B + lane],
        s[(row + 3) * B + lane],
    )


@njit(inline=True)
def _put3(s: np.ndarray, row: int, lane: int, v: tuple) -> None:
    s[row * B + lane], s[(row + 1) * B + lane], s[(row + 2) * B + lane] = v[0], v[1], v[2]


@njit(inline=True)
def _put4(s: np.ndarray, row: int, lane: int, v: tuple) -> None:
    s[row * B + lane], s[(row + 1) * B + lane] = v[0], v[1]
    s[(row + 2) * B + lane], s[(row + 3) * B + lane] = v[2], v[3]


@njit(inline=True)
def _velocity_command(
    p: tuple, h: float, smooth: bool, r: tuple, u: tuple, v: tuple, ref: tuple, integral: tuple
) -> tuple:
    """Velocity mode's outer loop: ``(z, collective, ref', integral')``, the unit thrust axis
    asked for, the collective thrust command and the updated velocity reference and integral
    (``smooth``: the reference follows the setpoint with ``reference_tau`` > 0, else jumps)."""
    vx, vy, vz = v
    rx, ry, rz = ref
    ix, iy, iz = integral
    sx, sy = u[0] * p[MAX_SPEED_XY], u[1] * p[MAX_SPEED_XY]
    norm = sqrt(sx * sx + sy * sy)
    k = min(norm, p[MAX_SPEED_XY]) / max(norm, 1e-12)
    sx, sy = _heading(r, sx * k, sy * k)
    sz = u[2] * p[MAX_SPEED_Z]
    if smooth:
        t = max(p[REFERENCE_TAU], h)
        bx, by, bz = (sx - rx) / t, (sy - ry) / t, (sz - rz) / t
        norm = sqrt(bx * bx + by * by + bz * bz)
        k = min(norm, p[REFERENCE_ACCEL]) / max(norm, 1e-12)
        bx, by, bz = bx * k, by * k, bz * k
        rx, ry, rz = rx + bx * h, ry + by * h, rz + bz * h
    else:
        rx, ry, rz, bx, by, bz = sx, sy, sz, 0.0, 0.0, 0.0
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
    norm = sqrt(fx * fx + fy * fy)
    k = min(norm, fz * p[TAN_MAX_TILT]) / max(norm, 1e-12)
    fx, fy = fx * k, fy * k
    norm = sqrt(fx * fx + fy * fy + fz * fz)
    z = (fx / norm, fy / norm, fz / norm)
    collective = p[MASS] * max(fx * r[2] + fy * r[5] + fz * r[8], 0.0)
    return z, collective, (rx, ry, rz), (ix, iy, iz)


@njit(inline=True)
def _throttle_collective(p: tuple, r: tuple, u0: float) -> float:
    """Attitude and rates modes: the collective thrust command, tilt-compensated."""
    cos_tilt = max(r[8], p[MIN_TILT_COS])
    return p[HOVER_THRUST] * (1.0 + u0 * p[THROTTLE_RANGE]) / cos_tilt


@njit(inline=True)
def _motor_commands(p: tuple, u: tuple) -> tuple:
    """Motors mode: the rotor speed commands."""
    return (
        0.5 * (u[0] + 1.0) * p[MAX_ROTOR_SPEED],
        0.5 * (u[1] + 1.0) * p[MAX_ROTOR_SPEED],
        0.5 * (u[2] + 1.0) * p[MAX_ROTOR_SPEED],
        0.5 * (u[3] + 1.0) * p[MAX_ROTOR_SPEED],
    )


@njit(inline=True)
def _rate_setpoint(mode: int, p: tuple, r: tuple, u: tuple, tilt: tuple, angle: float) -> tuple:
    """The body-rate setpoint: commanded (rates mode), else the tilt rate from
    :func:`_tilt_error`'s terms ``tilt`` and the angle, plus the heading rate."""
    if mode == 2:
        rs = RATE_SCALE
        return u[1] * p[rs], u[2] * p[rs + 1], u[3] * p[rs + 2]
    sp0, sp1, sp2 = _tilt_rate(r, tilt[0], tilt[1], tilt[2], tilt[3], angle, p[ATTITUDE_P])
    yaw_rate = u[3] * p[YAW_RATE_SCALE]
    return sp0 + r[6] * yaw_rate, sp1 + r[7] * yaw_rate, sp2 + r[8] * yaw_rate


@njit(inline=True)
def _rate_loop(
    p: tuple,
    h: float,
    sp: tuple,
    w: tuple,
    a: tuple,
    integral: tuple,
    collective: float,
    inv_kf: float,
    arm_share: float,
    yaw_share: float,
) -> tuple:
    """The rate loop, torque command and mixer: ``(c, integral')``, the rotor speed commands
    for the body-rate setpoint ``sp`` and the updated rate integral."""
    wx, wy, wz = w
    ax, ay, az = a
    jx, jy, jz = integral
    kp, ki, kd, lim, ine = RATE_P, RATE_I, RATE_D, p[RATE_I_LIMIT], INERTIA
    ex, ey, ez = sp[0] - wx, sp[1] - wy, sp[2] - wz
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
    c0 = sqrt(_clip(b0 + yaw, 0.0, top) * inv_kf)
    c1 = sqrt(_clip(b1 + yaw, 0.0, top) * inv_kf)
    c2 = sqrt(_clip(b2 - yaw, 0.0, top) * inv_kf)
    c3 = sqrt(_clip(b3 - yaw, 0.0, top) * inv_kf)
    return (c0, c1, c2, c3), (jx, jy, jz)


@njit(inline=True)
def _rotor_wrench(p: tuple, decay: float, c: tuple, o: tuple, kf: float) -> tuple:
    """``(o', collective, torque)``: the motor lag of the rotor speeds ``o`` to the commands
    ``c``, the thrust (plant coefficient ``kf``) and the rotors' torque."""
    o0 = c[0] + (o[0] - c[0]) * decay
    o1 = c[1] + (o[1] - c[1]) * decay
    o2 = c[2] + (o[2] - c[2]) * decay
    o3 = c[3] + (o[3] - c[3]) * decay
    t0, t1, t2, t3 = kf * (o0 * o0), kf * (o1 * o1), kf * (o2 * o2), kf * (o3 * o3)
    collective = t0 + t1 + t2 + t3
    d, kappa = p[HALF_ARM], p[KAPPA]
    tx = -d * t0 + d * t1 + d * t2 - d * t3
    ty = -d * t0 + d * t1 - d * t2 + d * t3
    tz = -kappa * t0 - kappa * t1 + kappa * t2 + kappa * t3
    return (o0, o1, o2, o3), collective, (tx, ty, tz)


@njit(inline=True)
def _body_step(
    p: tuple,
    h: float,
    r: tuple,
    collective: float,
    torque: tuple,
    v: tuple,
    w: tuple,
    air: tuple,
    weight: float,
    step: float,
    inv_j: tuple,
) -> tuple:
    """``(v', w', a)``: forces with drag in the air-relative velocity ``v - air``, torques with
    rotational drag, and the semi-implicit Euler step of the velocity and body rates."""
    vx, vy, vz = v
    wx, wy, wz = w
    dx, dy, dz = _drag(p, r, vx - air[0], vy - air[1], vz - air[2])
    fx = r[2] * collective - dx
    fy = r[5] * collective - dy
    fz = r[8] * collective - dz - weight
    dr, ine = DRAG_ROTATIONAL, INERTIA
    tx, ty, tz = torque[0] - p[dr] * wx, torque[1] - p[dr + 1] * wy, torque[2] - p[dr + 2] * wz
    vx, vy, vz = vx + fx * step, vy + fy * step, vz + fz * step
    g0, g1, g2 = _cross(wx, wy, wz, p[ine] * wx, p[ine + 1] * wy, p[ine + 2] * wz)
    ax = (tx - g0) * inv_j[0]
    ay = (ty - g1) * inv_j[1]
    az = (tz - g2) * inv_j[2]
    return (vx, vy, vz), (wx + ax * h, wy + ay * h, wz + az * h), (ax, ay, az)


@njit(inline=True)
def _quaternion_step(q: tuple, e: tuple, dw: float, k: float) -> tuple:
    """``normalize(q ⊗ exp(e / 2))`` for the rotation vector ``e = ω h`` and its half-angle
    functions ``dw = cos(θ/2)``, ``k = sin(θ/2) / θ``."""
    qw, qx, qy, qz = q
    dx, dy, dz = e[0] * k, e[1] * k, e[2] * k
    nw = qw * dw - qx * dx - qy * dy - qz * dz
    nx = qw * dx + qx * dw + qy * dz - qz * dy
    ny = qw * dy - qx * dz + qy * dw + qz * dx
    nz = qw * dz + qx * dy - qy * dx + qz * dw
    inv = 1.0 / sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
    return nw * inv, nx * inv, ny * inv, nz * inv


@njit(inline=True)
def _load(
    mode: int,
    s: np.ndarray,
    start: int,
    m: int,
    width: int,
    p: tuple,
    h: float,
    action: np.ndarray,
    s_in: tuple,
    scale: np.ndarray,
) -> None:
    """Envs ``start .. start + m`` into lanes ``0 .. m`` of ``s``: their state and inputs (the
    rows below ``GX``); lanes ``m .. width`` get copies of lane 0 (finite, never read back)."""
    row = 0
    for a in s_in:
        for c in range(a.shape[1]):
            for lane in range(m):
                s[(row + c) * B + lane] = a[start + lane, c]
        row += a.shape[1]
    for lane in range(m):
        i = start + lane
        u0 = _clip(action[i, 0], -1.0, 1.0)
        u1 = _clip(action[i, 1], -1.0, 1.0)
        u2 = _clip(action[i, 2], -1.0, 1.0)
        u3 = _clip(action[i, 3], -1.0, 1.0)
        _put4(s, U0, lane, (u0, u1, u2, u3))
        if mode == 0:  # attitude: the thrust axis asked for in the heading frame
            roll, pitch = u1 * p[MAX_TILT], u2 * p[MAX_TILT]
            cos_roll = c_cos(roll)
            h0 = cos_roll * c_sin(pitch)
            h1 = -c_sin(roll)
            h2 = cos_roll * c_cos(pitch)
            _put3(s, H0, lane, (h0, h1, h2))
        mass_scale, thrust_scale = scale[i, 0], scale[i, 1]
        step = h / (p[MASS] * mass_scale)
        _put3(s, STEP, lane, (step, p[HOVER_THRUST] * mass_scale, p[K_F] * thrust_scale))
    for row in range(GX):
        for lane in range(m, width):
            s[row * B + lane] = s[row * B]
    for lane in range(m, width):
        s[TILT_ANGLE * B + lane] = 0.0  # the scalar atan2 loop runs over lanes 0 .. m only


@njit(inline=True)
def _load_wind(s: np.ndarray, start: int, m: int, width: int, wind: np.ndarray) -> None:
    """The air velocity ``wind`` (N, 3) of the envs into rows ``GX .. GZ``."""
    for lane in range(m):
        _put3(s, GX, lane, (wind[start + lane, 0], wind[start + lane, 1], wind[start + lane, 2]))
    for lane in range(m, width):
        _put3(s, GX, lane, (s[GX * B], s[GY * B], s[GZ * B]))


@njit(inline=True)
def _inner_step(
    mode: int,
    smooth: bool,
    s: np.ndarray,
    m: int,
    width: int,
    p: tuple,
    h: float,
    decay: float,
    inv_j: tuple,
    inv_kf: float,
    arm_share: float,
    yaw_share: float,
) -> None:
    """One inner step of the block's lanes: loops over ``width`` lanes with arithmetic, square
    roots and selects only, which LLVM vectorises, around scalar loops over the ``m`` envs for
    the library calls (atan2 of the tilt angle; cos, sin of rotations of ``SERIES_MAX_ANGLE``
    or more)."""
    # 1. R; the collective thrust command; the tilt error up to its angle; the velocity loop
    for lane in range(width):
        r = _matrix(_get4(s, QW, lane))
        _put3(s, R0, lane, (r[0], r[1], r[2]))
        _put3(s, R0 + 3, lane, (r[3], r[4], r[5]))
        _put3(s, R0 + 6, lane, (r[6], r[7], r[8]))
        u = _get4(s, U0, lane)
        if mode == 1:  # velocity
            v, ref, integral = _get3(s, VX, lane), _get3(s, RX, lane), _get3(s, IX, lane)
            z, collective, ref, integral = _velocity_command(p, h, smooth, r, u, v, ref, integral)
            _put3(s, RX, lane, ref)
            _put3(s, IX, lane, integral)
        elif mode == 0:  # attitude
            z0, z1 = _heading(r, s[H0 * B + lane], s[H1 * B + lane])
            z = (z0, z1, s[H2 * B + lane])
            collective = _throttle_collective(p, r, u[0])
        else:  # rates; motors (no controller: the compiler drops what it does not store)
            z = (0.0, 0.0, 1.0)
            collective = _throttle_collective(p, r, u[0])
        if mode <= 2:
            s[COLLECTIVE * B + lane] = collective
        if mode <= 1:
            x0, x1, x2, sin_angle, cos_angle = _tilt_error(r, z[0], z[1], z[2])
            _put3(s, TILT_X, lane, (x0, x1, x2))
            s[TILT_SIN * B + lane], s[TILT_COS * B + lane] = sin_angle, cos_angle
    # 2. the tilt angle, from the C library
    if mode <= 1:
        for lane in range(m):
            s[TILT_ANGLE * B + lane] = c_atan2(s[TILT_SIN * B + lane], s[TILT_COS * B + lane])
    # 3. the rate loop and mixer, the rotors, the rigid body but its attitude
    for lane in range(width):
        r = _get3(s, R0, lane) + _get3(s, R0 + 3, lane) + _get3(s, R0 + 6, lane)
        u = _get4(s, U0, lane)
        w, a = _get3(s, WX, lane), _get3(s, AX, lane)
        if mode == 3:  # motors
            c = _motor_commands(p, u)
        else:
            tilt = _get4(s, TILT_X, lane)  # x0, x1, x2, sin
            sp = _rate_setpoint(mode, p, r, u, tilt, s[TILT_ANGLE * B + lane])
            integral = _get3(s, JX, lane)
            collective = s[COLLECTIVE * B + lane]
            c, integral = _rate_loop(
                p, h, sp, w, a, integral, collective, inv_kf, arm_share, yaw_share
            )
            _put3(s, JX, lane, integral)
        o, collective, torque = _rotor_wrench(p, decay, c, _get4(s, O0, lane), s[KF * B + lane])
        v, w, a = _body_step(
            p, h, r, collective, torque, _get3(s, VX, lane), w, _get3(s, GX, lane),
            s[WEIGHT * B + lane], s[STEP * B + lane], inv_j,
        )  # fmt: skip
        px, py, pz = _get3(s, PX, lane)
        _put3(s, PX, lane, (px + v[0] * h, py + v[1] * h, pz + v[2] * h))
        _put4(s, O0, lane, o)
        _put3(s, VX, lane, v)
        _put3(s, WX, lane, w)
        _put3(s, AX, lane, a)
        e0, e1, e2 = w[0] * h, w[1] * h, w[2] * h
        theta_sq = e0 * e0 + e1 * e1 + e2 * e2
        s[THETA_SQ * B + lane] = theta_sq
        s[HALF_COS * B + lane], s[HALF_SINC * B + lane] = _half_angle_series(theta_sq)
    # 4. the half-angle functions of large rotations, from the C library
    for lane in range(m):
        theta_sq = s[THETA_SQ * B + lane]
        if not theta_sq < SERIES_MAX_ANGLE * SERIES_MAX_ANGLE:
            s[HALF_COS * B + lane], s[HALF_SINC * B + lane] = _half_angle_exact(theta_sq)
    # 5. the attitude
    for lane in range(width):
        w = _get3(s, WX, lane)
        e = (w[0] * h, w[1] * h, w[2] * h)
        q = _quaternion_step(_get4(s, QW, lane), e, s[HALF_COS * B + lane], s[HALF_SINC * B + lane])
        _put4(s, QW, lane, q)


@njit(inline=True)
def _block(
    mode: int,
    smooth: bool,
    start: int,
    p: tuple,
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
    """All steps of the envs ``start .. start + B`` (fewer in the last block): their state and
    inputs into a scratch block, ``wind.shape[0]`` steps of ``n_inner`` inner steps each (step
    ``k`` under ``wind[k]``, the positions after it into ``path[k]``), the state out."""
    m = min(B, action.shape[0] - start)
    width = min(B, (m + LANE_ROUND - 1) // LANE_ROUND * LANE_ROUND)
    s = np.empty(N_ROWS * B)
    _load(mode, s, start, m, width, p, h, action, s_in, scale)
    ine = INERTIA
    # per-step constants, hoisted (reciprocals: products instead of divisions, ~1 ulp apart)
    inv_j = (1.0 / p[ine], 1.0 / p[ine + 1], 1.0 / p[ine + 2])
    inv_kf = 1.0 / p[K_F]
    arm_share = 0.25 / p[HALF_ARM]
    yaw_share = -0.25 / p[KAPPA]
    for j in range(wind.shape[0]):
        _load_wind(s, start, m, width, wind[j])
        for _ in range(n_inner):
            _inner_step(mode, smooth, s, m, width, p, h, decay, inv_j, inv_kf, arm_share, yaw_share)
        for lane in range(m):
            path[j, start + lane, 0], path[j, start + lane, 1], path[j, start + lane, 2] = _get3(
                s, PX, lane
            )
    row = 0
    for a in s_out:
        for c in range(a.shape[1]):
            for lane in range(m):
                a[start + lane, c] = s[(row + c) * B + lane]
        row += a.shape[1]


@functools.cache
def _kernel(mode: int, smooth: bool, parallel: bool) -> Callable[..., None]:
    """The compiled step of one control mode (``MODES`` index) over blocks of ``B`` envs, blocks
    split over threads if ``parallel``. ``mode`` and ``smooth`` are closure constants, so that
    numba compiles them in and the lane loops have no branches on them (and the on-disk cache
    keys each variant by them)."""

    def kernel(params, n_inner, h, decay, action, wind, s_in, s_out, path, scale):
        p = to_fixed_tuple(params, N_PARAMETERS)  # values, not loads: no aliasing with ``s``
        for b in prange((action.shape[0] + B - 1) // B):
            _block(
                mode, smooth, b * B, p, n_inner, h, decay, action, wind, s_in, s_out, path, scale
            )

    return njit(parallel=parallel)(kernel)


STATE_KEYS = (
    "position",
    "velocity",
    "quaternion",
    "angular_velocity",
    "rotor_speed",
    "angular_acceleration",
    "velocity_reference",
    "velocity_integral",
    "rate_integral",
)
"""The state entries in kernel order."""

PLANT_SCALE = "plant_scale"
"""The state entry (N, 2) of per-env (mass, thrust coefficient) factors: the airframe as it
is, which the controller does not know (it keeps the nominal values). Read, never changed."""


def _wind_steps(wind: np.ndarray, n: int) -> np.ndarray:
    """``wind`` as a contiguous (R, N, 3) float64 array: (R, N, 3) as it is, else (1, N, 3)."""
    if np.ndim(wind) == 3:
        steps = wind
    elif np.shape(wind) == (n, 3):
        steps = np.asarray(wind)[None]  # a view (``broadcast_to`` costs microseconds)
    else:
        steps = np.broadcast_to(wind, (1, n, 3))
    return np.ascontiguousarray(steps, dtype=np.float64)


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
    wind = _wind_steps(wind, n)
    path = np.empty((wind.shape[0], n, 3))
    scale = state.get(PLANT_SCALE)
    scale = np.ones((n, 2)) if scale is None else np.ascontiguousarray(scale, dtype=np.float64)
    params = np.ascontiguousarray(params, dtype=np.float64)
    smooth = mode == "velocity" and bool(params[REFERENCE_TAU] != 0.0)
    kernel = _kernel(MODES.index(mode), smooth, use_parallel(n))
    kernel(params, n_inner, h, motor_decay, action, wind, s_in, s_out, path, scale)
    out = dict(zip(STATE_KEYS, s_out, strict=True))
    if PLANT_SCALE in state:
        out[PLANT_SCALE] = state[PLANT_SCALE]
    return out, path


__all__ = [
    "MODES",
    "N_PARAMETERS",
    "PLANT_SCALE",
    "STATE_KEYS",
    "QuadrotorParameters",
    "quadrotor_step",
]
