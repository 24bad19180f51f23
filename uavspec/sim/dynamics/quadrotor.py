"""X quadrotor: rigid body, four lagged rotors, drag in the air flow, cascaded PID controller.

Frames: world ENU (z up), body FLU (x forward, y left, z up), quaternion (w, x, y, z) body ->
world. Rotor layout, thrust and torque model: :mod:`uavspec.sim.dynamics._rotors`; integrator:
:mod:`uavspec.sim.dynamics._rigid_body`; controller loops and gains:
:mod:`uavspec.sim.dynamics._pid`.

Forces and torques (``R`` body -> world, ``v_a = R^T (v - wind)`` the air-relative velocity in
the body frame, products of 3-vectors element-wise)::

    F = R (T ẑ - c_lin v_a - c_quad |v_a| v_a) - m g ẑ
    τ = τ_rotors - c_rot ω

``step(dt)`` runs ``n = ceil(dt / inner_dt)`` equal inner steps of ``h = dt / n``; each runs the
controller on the current state, the motor lag, then one semi-implicit Euler step.

Backends (:mod:`uavspec.sim._jit`): by default ``step`` runs the compiled kernel
:mod:`uavspec.sim.dynamics._quadrotor_kernel` (all inner steps of all envs in one call, the
envs in blocks of SIMD lanes, the same equations to ~1e-12); with the ``numpy`` backend it runs
the batched numpy code below, the readable reference. ``Quadrotor(config, backend=...)`` fixes
the choice for one instance.

Control modes (``control``), every channel in [-1, 1] (``u`` below), ``T_h = m g`` the hover
thrust, ``c = max(R_zz, 0.5)`` the cosine of the tilt (compensation capped at 60°)::

    attitude  throttle, roll, pitch, yaw_rate
              T = T_h (1 + u_throttle throttle_range) / c   (0: no vertical force at any
              steady tilt; the motor lag during a fast 35° tilt leaves < 5 cm/s of sink)
              roll/pitch setpoints u max_tilt_deg (ZYX Euler angles at the current heading;
              roll > 0 banks right, pitch > 0 noses down and accelerates forward),
              heading rate u max_yaw_rate_deg
    velocity  vx, vy, vz, yaw_rate
              v_sp = R_yaw (u_vx, u_vy) max_speed_xy (norm capped at max_speed_xy),
              u_vz max_speed_z up; 0 brakes to a hover; thrust axis within max_tilt_deg
    rates     throttle, roll_rate, pitch_rate, yaw_rate
              T as in attitude; body rates u max_rate_deg (roll, pitch), u max_yaw_rate_deg (yaw)
    motors    motor_0 .. motor_3 (rotor order of _rotors)
              ω_cmd = (u + 1) / 2 max_rotor_speed; -1 stops a rotor

Closed-loop performance with the defaults (still air, dt 0.02 s; checked by the tests): a vx
step 0 -> 1 m/s settles to within 2 % in under 1.5 s, a full-scale step 0 -> 5 m/s in under
2.0 s, both with under 2 % overshoot; a 20° roll step settles to within 2 % in under 0.6 s with
under 2 % overshoot; a heading-rate command is tracked within 2 % after 1.5 s.

State entries, each (N, ...): ``position`` (3) m, ``velocity`` (3) m/s, ``quaternion`` (4),
``angular_velocity`` (3) rad/s body, ``rotor_speed`` (4) rad/s, ``angular_acceleration`` (3)
rad/s² of the last inner step (the rate loop's D term), and the controller memory
``velocity_reference`` (3) m/s, ``velocity_integral`` (3) m/s², ``rate_integral`` (3) rad/s².
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from uavspec.sim._jit import Backend
from uavspec.sim.dynamics import _quadrotor_kernel
from uavspec.sim.dynamics._parameters import Vec3
from uavspec.sim.dynamics._pid import (
    MIN_LIFT_FRACTION,
    QuadrotorGains,
    pi_step,
    rate_loop,
    thrust_direction,
    tilt_rate_setpoint,
    torque_command,
    velocity_reference,
    yaw_rate_feedforward,
)
from uavspec.sim.dynamics._quadrotor_kernel import PLANT_SCALE, QuadrotorParameters
from uavspec.sim.dynamics._rigid_body import RigidBody, rigid_body_step
from uavspec.sim.dynamics._rotors import allocate, motor_lag, rotor_wrench
from uavspec.sim.dynamics.base import Dynamics
from uavspec.sim.dynamics.registry import DYNAMICS
from uavspec.sim.rotation import (
    heading,
    quat_from_yaw,
    quat_to_matrix,
    rotate,
    rotate_by_yaw,
    rotate_transposed,
)
from uavspec.sim.types import BodyState, State
from uavspec.spec.base import NonNegativeFloat, PositiveFloat, StrictModel

Control = Literal["attitude", "velocity", "rates", "motors"]

ACTION_NAMES: dict[str, tuple[str, ...]] = {
    "attitude": ("throttle", "roll", "pitch", "yaw_rate"),
    "velocity": ("vx", "vy", "vz", "yaw_rate"),
    "rates": ("throttle", "roll_rate", "pitch_rate", "yaw_rate"),
    "motors": ("motor_0", "motor_1", "motor_2", "motor_3"),
}

MIN_TILT_COSINE = 0.5
"""Tilt compensation of the throttle stops growing beyond 60° (at most twice the thrust)."""

CONTROLLER_MEMORY = ("velocity_reference", "velocity_integral", "rate_integral")
"""State entries the controller carries between inner steps (all (N, 3))."""

Vec3Positive = tuple[PositiveFloat, PositiveFloat, PositiveFloat]
Vec3NonNegative = tuple[NonNegativeFloat, NonNegativeFloat, NonNegativeFloat]


class QuadrotorConfig(StrictModel):
    """A ~1 kg X quadrotor with 0.25 m arms; every field in SI units (angles say ``_deg``)."""

    kind: Literal["quadrotor"] = "quadrotor"
    control: Control = Field("attitude", description="What the four action channels command.")
    mass: PositiveFloat = Field(1.0, description="Mass [kg].")
    inertia: Vec3Positive = Field(
        (0.0075, 0.0075, 0.013), description="Principal moments of inertia (x, y, z) [kg m^2]."
    )
    arm_length: PositiveFloat = Field(0.25, description="Centre to rotor axis [m].")
    radius: PositiveFloat = Field(0.35, description="Collision radius [m].")
    gravity: PositiveFloat = Field(9.81, description="Gravitational acceleration [m/s^2].")
    thrust_coefficient: PositiveFloat = Field(
        1.0e-5, description="k_f in T = k_f ω² per rotor [N s^2/rad^2]."
    )
    torque_coefficient: PositiveFloat = Field(
        1.6e-7, description="k_m in Q = k_m ω² (rotor drag torque) [N m s^2/rad^2]."
    )
    motor_time_constant: PositiveFloat = Field(
        0.02, description="First-order lag of rotor speed [s]."
    )
    max_rotor_speed: PositiveFloat = Field(1000.0, description="Largest rotor speed [rad/s].")
    drag_linear: Vec3NonNegative = Field(
        (0.1, 0.1, 0.15), description="Linear drag per body axis, on air velocity [N s/m]."
    )
    drag_quadratic: Vec3NonNegative = Field(
        (0.02, 0.02, 0.04), description="Quadratic drag per body axis [N s^2/m^2]."
    )
    drag_rotational: Vec3NonNegative = Field(
        (1e-3, 1e-3, 1e-3), description="Rotational drag per body axis [N m s/rad]."
    )
    throttle_range: float = Field(
        0.5, ge=0.0, le=1.0, description="Throttle ±1 adds ± this fraction of hover thrust [-]."
    )
    max_tilt_deg: float = Field(
        30.0, gt=0.0, lt=90.0, description="Roll/pitch setpoint at ±1; tilt limit [deg]."
    )
    max_yaw_rate_deg: PositiveFloat = Field(90.0, description="Heading rate at ±1 [deg/s].")
    max_rate_deg: PositiveFloat = Field(
        180.0, description="Roll/pitch rate at ±1 (rates control) [deg/s]."
    )
    max_speed_xy: PositiveFloat = Field(5.0, description="Horizontal speed at ±1 [m/s].")
    max_speed_z: PositiveFloat = Field(2.0, description="Vertical speed at ±1 [m/s].")
    inner_dt: PositiveFloat = Field(
        0.01,
        le=0.01,
        description="Largest inner control and integration step [s] (the closed-loop bounds "
        "in the module docstring hold at 0.005 and 0.01).",
    )
    gains: QuadrotorGains = Field(default_factory=QuadrotorGains, description="Cascaded PID gains.")

    @property
    def hover_thrust(self) -> float:
        """Total thrust that holds the weight, ``m g`` [N]."""
        return self.mass * self.gravity

    @property
    def hover_rotor_speed(self) -> float:
        """Rotor speed at which four rotors hold the weight, ``sqrt(m g / (4 k_f))`` [rad/s]."""
        return math.sqrt(self.hover_thrust / (4.0 * self.thrust_coefficient))

    @property
    def max_rotor_thrust(self) -> float:
        """Thrust of one rotor at full speed, ``k_f ω_max²`` [N]."""
        return self.thrust_coefficient * self.max_rotor_speed**2

    @model_validator(mode="after")
    def _can_hover(self) -> QuadrotorConfig:
        if self.hover_rotor_speed >= self.max_rotor_speed:
            raise ValueError(
                "max_rotor_speed must exceed the hover rotor speed sqrt(m g / (4 k_f)), but got "
                f"max_rotor_speed={self.max_rotor_speed} <= {self.hover_rotor_speed:.1f} rad/s"
            )
        return self


def kernel_parameters(config: QuadrotorConfig) -> QuadrotorParameters:
    """The compiled kernel's constants, each value computed as the numpy reference does."""
    c, g = config, config.gains
    max_tilt = math.radians(c.max_tilt_deg)
    return QuadrotorParameters(
        mass=c.mass,
        gravity=c.gravity,
        hover_thrust=c.mass * c.gravity,
        k_f=c.thrust_coefficient,
        kappa=c.torque_coefficient / c.thrust_coefficient,
        half_arm=c.arm_length / math.sqrt(2.0),
        max_thrust=c.max_rotor_thrust,
        max_rotor_speed=c.max_rotor_speed,
        throttle_range=c.throttle_range,
        max_tilt=max_tilt,
        tan_max_tilt=float(np.tan(max_tilt)),
        yaw_rate_scale=math.radians(c.max_yaw_rate_deg),
        max_speed_xy=c.max_speed_xy,
        max_speed_z=c.max_speed_z,
        min_lift=MIN_LIFT_FRACTION * c.gravity,
        reference_tau=g.reference_tau,
        reference_accel=g.reference_accel,
        velocity_i_limit=g.velocity_i_limit,
        drag_ff_per_mass=g.drag_feedforward / c.mass,
        attitude_p=g.attitude_p,
        rate_i_limit=g.rate_i_limit,
        min_tilt_cos=MIN_TILT_COSINE,
        inertia=_vec3(c.inertia),
        drag_linear=_vec3(c.drag_linear),
        drag_quadratic=_vec3(c.drag_quadratic),
        drag_rotational=_vec3(c.drag_rotational),
        rate_scale=_vec3(np.radians([c.max_rate_deg, c.max_rate_deg, c.max_yaw_rate_deg])),
        velocity_p=_vec3(g.velocity_p),
        velocity_i=_vec3(g.velocity_i),
        rate_p=_vec3(g.rate_p),
        rate_i=_vec3(g.rate_i),
        rate_d=_vec3(g.rate_d),
    )


def _vec3(values: Sequence[float] | np.ndarray) -> Vec3:
    x, y, z = (float(v) for v in values)
    return (x, y, z)


@DYNAMICS.register("quadrotor")
class Quadrotor(Dynamics[QuadrotorConfig]):
    """Batched X quadrotor (see the module docstring for the model and the action channels)."""

    Config = QuadrotorConfig

    def __init__(self, config: QuadrotorConfig, *, backend: Backend | None = None) -> None:
        super().__init__(config, backend=backend)
        c = config
        self._inertia = np.asarray(c.inertia, dtype=np.float64)
        self._drag_linear = np.asarray(c.drag_linear, dtype=np.float64)
        self._drag_quadratic = np.asarray(c.drag_quadratic, dtype=np.float64)
        self._drag_rotational = np.asarray(c.drag_rotational, dtype=np.float64)
        self._kappa = c.torque_coefficient / c.thrust_coefficient
        self._max_tilt = math.radians(c.max_tilt_deg)
        self._rate_scale = np.radians([c.max_rate_deg, c.max_rate_deg, c.max_yaw_rate_deg])
        self._kernel_params = kernel_parameters(c).pack()

    @property
    def action_names(self) -> tuple[str, ...]:
        return ACTION_NAMES[self.config.control]

    @property
    def collision_radius(self) -> float:
        return self.config.radius

    @property
    def hover_rotor_speed(self) -> float:
        """Rotor speed that holds the weight [rad/s]."""
        return self.config.hover_rotor_speed

    def initial_state(self, position: np.ndarray, yaw: np.ndarray) -> State:
        """Level, at rest, rotors at hover speed, integrators empty."""
        n = position.shape[0]
        return {
            "position": np.asarray(position, dtype=np.float64).copy(),
            "velocity": np.zeros((n, 3)),
            "quaternion": quat_from_yaw(np.asarray(yaw, dtype=np.float64)),
            "angular_velocity": np.zeros((n, 3)),
            "rotor_speed": np.full((n, 4), self.config.hover_rotor_speed),
            "angular_acceleration": np.zeros((n, 3)),
            "velocity_reference": np.zeros((n, 3)),
            "velocity_integral": np.zeros((n, 3)),
            "rate_integral": np.zeros((n, 3)),
            PLANT_SCALE: np.ones((n, 2)),
        }

    def step(self, state: State, action: np.ndarray, wind: np.ndarray, dt: float) -> State:
        """Advance ``dt`` s in ``ceil(dt / inner_dt)`` inner steps under a held ``action``."""
        n_inner = max(1, math.ceil(dt / self.config.inner_dt - 1e-9))
        h = dt / n_inner
        if self.backend == "numba":
            return self._kernel_step(state, action, wind, n_inner, h)[0]
        u = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        wind = np.asarray(wind, dtype=np.float64)
        for _ in range(n_inner):
            state = self._inner_step(state, u, wind, h)
        return state

    def step_path(
        self, state: State, action: np.ndarray, winds: np.ndarray, dt: float
    ) -> tuple[State, np.ndarray]:
        """``winds.shape[0]`` steps of ``dt`` s in one kernel call (numba backend): the same
        numbers as as many :meth:`step` calls, without the per-call array traffic."""
        if self.backend != "numba":
            return super().step_path(state, action, winds, dt)
        n_inner = max(1, math.ceil(dt / self.config.inner_dt - 1e-9))
        return self._kernel_step(state, action, winds, n_inner, dt / n_inner)

    def _kernel_step(
        self, state: State, action: np.ndarray, wind: np.ndarray, n_inner: int, h: float
    ) -> tuple[State, np.ndarray]:
        decay = math.exp(-h / self.config.motor_time_constant)
        return _quadrotor_kernel.quadrotor_step(
            self._kernel_params, self.config.control, state, action, wind, n_inner, h, decay
        )

    def position(self, state: State) -> np.ndarray:
        return state["position"]

    def body(self, state: State) -> BodyState:
        return BodyState(
            position=state["position"],
            velocity=state["velocity"],
            attitude=state["quaternion"],
            angular_velocity=state["angular_velocity"],
        )

    # --- one inner step ----------------------------------------------------------------

    def _inner_step(self, state: State, u: np.ndarray, wind: np.ndarray, h: float) -> State:
        c = self.config
        n = state["position"].shape[0]
        scale = state.get(PLANT_SCALE, np.ones((n, 2)))  # the airframe as it is (the plant)
        rotation = quat_to_matrix(state["quaternion"])
        command, memory = self._control(state, rotation, u, h)
        rotor_speed = motor_lag(state["rotor_speed"], command, c.motor_time_constant, h)
        k_f = (c.thrust_coefficient * scale[:, 1])[:, None]
        collective, torque = rotor_wrench(k_f * rotor_speed**2, c.arm_length, self._kappa)
        force = self._force(rotation, state["velocity"], wind, collective)
        force[:, 2] -= (c.mass * c.gravity) * scale[:, 0]
        torque = torque - self._drag_rotational * state["angular_velocity"]
        body = RigidBody(
            state["position"], state["velocity"], state["quaternion"], state["angular_velocity"]
        )
        mass = (c.mass * scale[:, 0])[:, None]
        body, angular_accel = rigid_body_step(body, force, torque, mass, self._inertia, h)  # type: ignore[arg-type]
        extra = {PLANT_SCALE: state[PLANT_SCALE]} if PLANT_SCALE in state else {}
        return {
            "position": body.position,
            "velocity": body.velocity,
            "quaternion": body.quaternion,
            "angular_velocity": body.angular_velocity,
            "rotor_speed": rotor_speed,
            "angular_acceleration": angular_accel,
            **memory,
            **extra,
        }

    def _force(
        self, rotation: np.ndarray, velocity: np.ndarray, wind: np.ndarray, collective: np.ndarray
    ) -> np.ndarray:
        """World force (N, 3) [N]: thrust and drag in the body frame, rotated (the caller
        subtracts the weight)."""
        return rotation[:, :, 2] * collective[:, None] - self._drag(rotation, velocity - wind)

    def _drag(self, rotation: np.ndarray, air_velocity: np.ndarray) -> np.ndarray:
        """Drag (N, 3) [N, world] opposing ``air_velocity`` (N, 3) [m/s, world] (sign: +drag)."""
        air = rotate_transposed(rotation, air_velocity)
        return rotate(rotation, self._drag_linear * air + self._drag_quadratic * np.abs(air) * air)

    # --- controller ----------------------------------------------------------------------

    def _control(
        self, state: State, rotation: np.ndarray, u: np.ndarray, h: float
    ) -> tuple[np.ndarray, State]:
        """Rotor speed commands (N, 4) [rad/s] and the controller's new memory entries."""
        c = self.config
        memory = {key: state[key] for key in CONTROLLER_MEMORY}
        if c.control == "motors":
            return 0.5 * (u + 1.0) * c.max_rotor_speed, memory
        if c.control == "velocity":
            rate_sp, collective, velocity_memory = self._velocity_mode(state, rotation, u, h)
            memory.update(velocity_memory)
        elif c.control == "attitude":
            rate_sp, collective = self._attitude_mode(rotation, u)
        else:
            rate_sp, collective = u[:, 1:4] * self._rate_scale, self._throttle(rotation, u)
        omega = state["angular_velocity"]
        alpha, memory["rate_integral"] = rate_loop(
            rate_sp, omega, state["angular_acceleration"], state["rate_integral"], c.gains, h
        )
        torque = torque_command(alpha, omega, self._inertia)
        thrust = allocate(collective, torque, c.arm_length, self._kappa, c.max_rotor_thrust)
        return np.sqrt(thrust / c.thrust_coefficient), memory

    def _throttle(self, rotation: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Tilt-compensated collective (N,) [N]: ``T_h (1 + u range) / max(R_zz, 0.5)``."""
        c = self.config
        cos_tilt = np.maximum(rotation[:, 2, 2], MIN_TILT_COSINE)
        return c.hover_thrust * (1.0 + u[:, 0] * c.throttle_range) / cos_tilt

    def _attitude_mode(self, rotation: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rate setpoint (N, 3) and collective (N,) for roll/pitch angles and a heading rate."""
        c = self.config
        roll, pitch = u[:, 1] * self._max_tilt, u[:, 2] * self._max_tilt
        z_heading = np.stack(
            [np.cos(roll) * np.sin(pitch), -np.sin(roll), np.cos(roll) * np.cos(pitch)], axis=1
        )
        yaw = heading(rotation[:, :, 0])  # of the body x axis
        z_desired = rotate_by_yaw(z_heading, yaw)
        yaw_rate = u[:, 3] * math.radians(c.max_yaw_rate_deg)
        rate_sp = tilt_rate_setpoint(rotation, z_desired, c.gains.attitude_p)
        return rate_sp + yaw_rate_feedforward(rotation, yaw_rate), self._throttle(rotation, u)

    def _velocity_mode(
        self, state: State, rotation: np.ndarray, u: np.ndarray, h: float
    ) -> tuple[np.ndarray, np.ndarray, State]:
        """Rate setpoint (N, 3), collective (N,) and velocity-loop memory for velocity commands.

        ``a = a_r + k_p (v_r - v) + I + drag(v) / m``, ``v_r`` the shaped reference of ``v_sp``.
        """
        c = self.config
        v_xy = u[:, :2] * c.max_speed_xy
        norm = np.sqrt(v_xy[:, 0] ** 2 + v_xy[:, 1] ** 2)
        v_xy = v_xy * (np.minimum(norm, c.max_speed_xy) / np.maximum(norm, 1e-12))[:, None]
        setpoint = np.concatenate([v_xy, u[:, 2:3] * c.max_speed_z], axis=1)
        yaw = heading(rotation[:, :, 0])  # of the body x axis
        setpoint = rotate_by_yaw(setpoint, yaw)
        g = c.gains
        reference, accel_ref = velocity_reference(
            state["velocity_reference"], setpoint, g.reference_tau, g.reference_accel, h
        )
        accel, integral = pi_step(
            reference - state["velocity"],
            state["velocity_integral"],
            g.velocity_p,
            g.velocity_i,
            g.velocity_i_limit,
            h,
        )
        drag = self._drag(rotation, state["velocity"])
        accel = accel + accel_ref + (g.drag_feedforward / c.mass) * drag
        specific_thrust, z_desired = thrust_direction(accel, c.gravity, self._max_tilt)
        collective = c.mass * np.maximum((specific_thrust * rotation[:, :, 2]).sum(axis=1), 0.0)
        yaw_rate = u[:, 3] * math.radians(c.max_yaw_rate_deg)
        rate_sp = tilt_rate_setpoint(rotation, z_desired, g.attitude_p)
        memory = {"velocity_reference": reference, "velocity_integral": integral}
        return rate_sp + yaw_rate_feedforward(rotation, yaw_rate), collective, memory
