"""3D point mass with a heading: acceleration or velocity-setpoint commands, quadratic drag.

Equations (world frame, semi-implicit Euler with step ``dt``)::

    a_cmd   = R_yaw @ (action[:3] * max_accel)                  (control: acceleration)
    a_cmd   = clip(gain * (R_yaw @ (action[:3] * max_speed) - v), max_accel)   (control: velocity)
    a       = a_cmd - (drag / mass) * |v - wind| (v - wind)     (gravity is held by thrust)
    v'      = v + a dt,   p' = p + v' dt,   yaw' = yaw + action[3] * max_yaw_rate * dt

``R_yaw`` rotates the heading frame into the world (``frame: heading``) or is the identity
(``frame: world``). With ``gravity_compensation: false`` gravity is added to ``a`` (free fall).
"""

from __future__ import annotations

from functools import cached_property
from typing import Literal

import numpy as np
from pydantic import Field

from uavspec.sim.dynamics import _point_mass_kernel
from uavspec.sim.dynamics.base import Dynamics, yaw_only_body
from uavspec.sim.dynamics.registry import DYNAMICS
from uavspec.sim.rotation import rotate_by_yaw
from uavspec.sim.types import BodyState, State
from uavspec.spec.base import NonNegativeFloat, PositiveFloat, StrictModel

GRAVITY = 9.81  # m/s^2


class PointMassConfig(StrictModel):
    kind: Literal["point_mass"] = "point_mass"
    control: Literal["acceleration", "velocity"] = Field(
        "velocity", description="What the first three action channels command."
    )
    frame: Literal["heading", "world"] = Field(
        "heading", description="Commands in the heading (yaw-only) frame or the world frame."
    )
    mass: PositiveFloat = Field(1.0, description="Mass [kg].")
    drag: NonNegativeFloat = Field(0.05, description="Quadratic drag coefficient [kg/m].")
    max_accel: PositiveFloat = Field(8.0, description="Largest commanded acceleration [m/s^2].")
    max_speed: PositiveFloat = Field(6.0, description="Speed at a velocity command of 1 [m/s].")
    velocity_gain: PositiveFloat = Field(4.0, description="Velocity-loop gain [1/s].")
    max_yaw_rate_deg: PositiveFloat = Field(90.0, description="Yaw rate at command 1 [deg/s].")
    radius: PositiveFloat = Field(0.25, description="Collision radius [m].")
    gravity_compensation: bool = Field(True, description="Thrust holds the weight implicitly.")


@DYNAMICS.register("point_mass")
class PointMass(Dynamics[PointMassConfig]):
    Config = PointMassConfig

    @property
    def action_names(self) -> tuple[str, ...]:
        prefix = "a" if self.config.control == "acceleration" else "v"
        return (f"{prefix}x", f"{prefix}y", f"{prefix}z", "yaw_rate")

    @property
    def collision_radius(self) -> float:
        return self.config.radius

    def initial_state(self, position: np.ndarray, yaw: np.ndarray) -> State:
        n = position.shape[0]
        return {
            "position": np.asarray(position, dtype=np.float64).copy(),
            "velocity": np.zeros((n, 3)),
            "yaw": np.asarray(yaw, dtype=np.float64).copy(),
            "yaw_rate": np.zeros(n),
        }

    def step(self, state: State, action: np.ndarray, wind: np.ndarray, dt: float) -> State:
        c = self.config
        v, yaw = state["velocity"], state["yaw"]
        command = action[:, :3].astype(np.float64)
        if c.frame == "heading":
            command = rotate_by_yaw(command, yaw)
        if c.control == "acceleration":
            a_cmd = command * c.max_accel
        else:
            a_cmd = c.velocity_gain * (command * c.max_speed - v)
            norm = np.linalg.norm(a_cmd, axis=1, keepdims=True)
            a_cmd = a_cmd * np.minimum(1.0, c.max_accel / np.maximum(norm, 1e-12))
        v_air = v - wind
        a = a_cmd - (c.drag / c.mass) * np.linalg.norm(v_air, axis=1, keepdims=True) * v_air
        if not c.gravity_compensation:
            a = a - np.array([0.0, 0.0, GRAVITY])
        v_next = v + a * dt
        yaw_rate = action[:, 3].astype(np.float64) * np.deg2rad(c.max_yaw_rate_deg)
        return {
            "position": state["position"] + v_next * dt,
            "velocity": v_next,
            "yaw": np.mod(yaw + yaw_rate * dt + np.pi, 2 * np.pi) - np.pi,
            "yaw_rate": yaw_rate,
        }

    def step_path(
        self, state: State, action: np.ndarray, winds: np.ndarray, dt: float
    ) -> tuple[State, np.ndarray]:
        """Every step of ``winds`` in one kernel call (numba backend): the numbers of as many
        :meth:`step` calls, bit for bit."""
        if self.backend != "numba":
            return super().step_path(state, action, winds, dt)
        position, velocity, yaw, yaw_rate, path = _point_mass_kernel.point_mass_path(
            np.ascontiguousarray(state["position"], dtype=np.float64),
            np.ascontiguousarray(state["velocity"], dtype=np.float64),
            np.ascontiguousarray(state["yaw"], dtype=np.float64),
            np.ascontiguousarray(action, dtype=np.float64),
            np.ascontiguousarray(winds, dtype=np.float64),
            float(dt),
            *self._kernel_constants,
        )
        new = {"position": position, "velocity": velocity, "yaw": yaw, "yaw_rate": yaw_rate}
        return new, path

    @cached_property
    def _kernel_constants(self) -> tuple[bool, bool, float, float, float, float, float, float]:
        """The config's arguments of :func:`_point_mass_kernel.point_mass_path`, in order
        (the config is frozen)."""
        c = self.config
        return (
            c.frame == "heading",
            c.control == "velocity",
            float(c.max_accel),
            float(c.max_speed),
            float(c.velocity_gain),
            c.drag / c.mass,
            0.0 if c.gravity_compensation else GRAVITY,
            float(np.deg2rad(c.max_yaw_rate_deg)),
        )

    def position(self, state: State) -> np.ndarray:
        return state["position"]

    def body(self, state: State) -> BodyState:
        if self.backend == "numba":
            attitude, omega = _point_mass_kernel.point_mass_attitude(
                np.ascontiguousarray(state["yaw"], dtype=np.float64),
                np.ascontiguousarray(state["yaw_rate"], dtype=np.float64),
            )
            return BodyState(state["position"], state["velocity"], attitude, omega)
        return yaw_only_body(state)

    def body_rows(self, state: State, previous: BodyState, rows: np.ndarray) -> BodyState:
        """:meth:`body`, the attitude and body rates of the ``rows`` only (numba backend)."""
        if self.backend != "numba":
            return self.body(state)
        attitude, omega = _point_mass_kernel.point_mass_attitude_rows(
            np.ascontiguousarray(state["yaw"], dtype=np.float64),
            np.ascontiguousarray(state["yaw_rate"], dtype=np.float64),
            np.ascontiguousarray(previous.attitude, dtype=np.float64),
            np.ascontiguousarray(previous.angular_velocity, dtype=np.float64),
            np.asarray(rows, dtype=np.int64),
        )
        return BodyState(state["position"], state["velocity"], attitude, omega)
