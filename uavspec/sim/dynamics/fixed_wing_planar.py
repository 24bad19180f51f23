"""Planar fixed-wing aircraft (Källström & Heintz 2020): coordinated turns by load factor, a
first-order speed response within Mach bounds, altitude held at the spawn height.

State per aircraft: position ``p`` (N, 3) [m], heading ``yaw`` = psi (N,) [rad, from +x
counter-clockwise, as every model's yaw], airspeed ``speed`` = v (N,) [m/s], the turn rate
``yaw_rate`` (N,) [rad/s] and load factor ``load_factor`` (N,) [g] flown in the last step (what
the body view and diagnostics read), and the world velocity ``velocity`` (N, 3) =
``v (cos psi, sin psi, 0)``. ``z`` never changes (altitude hold; ``velocity[:, 2]`` is 0).

Speed: the commanded speed ``v_cmd`` (in ``[mach_min, mach_max] * speed_of_sound``) is
approached at first order, ``dv/dt = (v_cmd - v) / speed_time_constant``, integrated exactly::

    v' = v_cmd + (v - v_cmd) exp(-dt / tau)
    v_bar = v_cmd + (v - v_cmd) (tau / dt) (1 - exp(-dt / tau))      (mean speed over the step)

Turns: at load factor ``n`` [g] the turn rate is ``omega = g sqrt(n^2 - 1) / v`` (radius
``v^2 / (g sqrt(n^2 - 1))``); positive ``omega`` turns left (counter-clockwise). Each step
flies the exact circular arc of constant ``omega`` at ``v_bar`` (``omega`` from ``v_bar``)::

    theta = omega dt,   psi' = wrap(psi + theta)
    p'    = p + v_bar dt (cos psi S - sin psi C,  sin psi S + cos psi C,  0)
    S = sin(theta) / theta,   C = (1 - cos theta) / theta       (S -> 1, C -> 0 as theta -> 0)

which is ``p + (v/omega) (sin(psi + theta) - sin psi, cos psi - cos(psi + theta))`` written
without the division by ``omega`` (straight flight is the limit, bit-stable). At constant speed
the path is the closed-form circle exactly.

Action modes (``control``), every channel in [-1, 1] (clipped):

- ``turn`` (``turn``, ``speed``): ``n = n_min + |a| (n_max - n_min)`` turning towards
  ``sign(a)`` (``a > 0`` left). ``a = 0`` exactly flies straight (``sign(0) = 0``) whatever
  ``n_min``; with ``n_min = 1`` the map is continuous through straight flight, with
  ``n_min > 1`` (the paper's [2, 4] g) every other command turns at ``n_min`` or more.
- ``heading`` (``heading``, ``speed``): a world heading ``psi_cmd = a pi`` flown by the
  autopilot below.
- ``goal`` (``goal_x``, ``goal_y``, ``speed``): the goal point
  ``goal_center + a * goal_scale`` [m] (the dynamics do not see the world, so the scale is a
  field: set it to the world's half extent), flown to by the autopilot with
  ``psi_cmd = atan2(goal - p)``.

The heading autopilot turns the short way, ``e = wrap(psi_cmd - psi)`` in [-pi, pi), at
``omega = sign(e) min(heading_gain |e|, omega_max, |e| / dt)`` with
``omega_max = g sqrt(n_max^2 - 1) / v_bar``: proportional, never above ``n_max``, and never
past the setpoint within a step (its load factor lies in [1, n_max]; ``n_min`` bounds the
``turn`` channel only, since settling on a heading needs straight flight).

The speed channel in every mode: ``v_cmd = speed_of_sound (mach_min + (a + 1) / 2
(mach_max - mach_min))``.

Attitude is kept level: the body view's quaternion is the pure yaw rotation (no bank angle is
modelled; a coordinated turn would bank by ``atan(sqrt(n^2 - 1))``) and its body rates are
``(0, 0, yaw_rate)``. Wind is ignored (the air mass is still: at these speeds a few m/s of wind
is noise). The model is pure numpy: there is no compiled kernel, so both backends run the same
code (``backend`` is accepted and changes nothing); ``step_path`` is the base class's loop of
:meth:`step`.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from uavspec.sim.dynamics.base import Dynamics, yaw_only_body
from uavspec.sim.dynamics.registry import DYNAMICS
from uavspec.sim.types import BodyState, State
from uavspec.spec.base import PositiveFloat, Scalar, StrictModel

Control = Literal["turn", "heading", "goal"]

ACTION_NAMES: dict[str, tuple[str, ...]] = {
    "turn": ("turn", "speed"),
    "heading": ("heading", "speed"),
    "goal": ("goal_x", "goal_y", "speed"),
}


class FixedWingPlanarConfig(StrictModel):
    """A fighter-like aircraft in the horizontal plane; SI units, load factors in g."""

    kind: Literal["fixed_wing_planar"] = "fixed_wing_planar"
    control: Control = Field(
        "turn",
        description="What the action channels command: a signed load factor (turn), a world "
        "heading (heading) or a goal point (goal), each with a commanded speed.",
    )
    speed_of_sound: PositiveFloat = Field(340.0, description="Speed of sound [m/s].")
    mach_min: PositiveFloat = Field(0.4, description="Slowest commanded speed [Mach].")
    mach_max: PositiveFloat = Field(1.2, description="Fastest commanded speed [Mach].")
    initial_mach: PositiveFloat = Field(
        0.8, description="Speed at spawn [Mach], within [mach_min, mach_max]."
    )
    speed_time_constant: PositiveFloat = Field(
        10.0, description="Time constant of the first-order speed response [s]."
    )
    n_min: float = Field(
        1.0, ge=1.0, le=100.0, description="Load factor at a turn command of 0+ [g] (turn)."
    )
    n_max: float = Field(4.0, gt=1.0, le=100.0, description="Largest load factor [g].")
    gravity: PositiveFloat = Field(9.81, description="Gravitational acceleration [m/s^2].")
    heading_gain: PositiveFloat = Field(
        1.0, description="Heading autopilot: turn rate per rad of heading error [1/s]."
    )
    goal_scale: PositiveFloat = Field(
        30000.0, description="Goal offset from goal_center at a goal command of 1 [m] (goal)."
    )
    goal_center: tuple[Scalar, Scalar] = Field(
        (0.0, 0.0), description="Goal point at a goal command of 0, (x, y) [m] (goal)."
    )
    radius: PositiveFloat = Field(10.0, description="Collision radius [m].")

    @model_validator(mode="after")
    def _ordered(self) -> FixedWingPlanarConfig:
        if self.mach_min > self.mach_max:
            raise ValueError(
                f"mach_min must not exceed mach_max, but got {self.mach_min} > {self.mach_max}"
            )
        if not self.mach_min <= self.initial_mach <= self.mach_max:
            raise ValueError(
                f"initial_mach must lie in [mach_min, mach_max] = [{self.mach_min}, "
                f"{self.mach_max}], but got {self.initial_mach}"
            )
        if self.n_min > self.n_max:
            raise ValueError(f"n_min must not exceed n_max, but got {self.n_min} > {self.n_max}")
        return self


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """``angle`` wrapped into [-pi, pi)."""
    return np.mod(angle + np.pi, 2 * np.pi) - np.pi


def turn_rate(load_factor: np.ndarray, speed: np.ndarray, gravity: float) -> np.ndarray:
    """Turn rate [rad/s] of a level coordinated turn at ``load_factor`` [g] and ``speed``."""
    return gravity * np.sqrt(np.maximum(load_factor * load_factor - 1.0, 0.0)) / speed


def load_factor(omega: np.ndarray, speed: np.ndarray, gravity: float) -> np.ndarray:
    """The load factor [g] of a level turn at rate ``omega`` and ``speed`` (inverse of
    :func:`turn_rate`): ``sqrt(1 + (omega v / g)^2)``."""
    return np.sqrt(1.0 + (omega * speed / gravity) ** 2)


def arc(
    position: np.ndarray, yaw: np.ndarray, speed: np.ndarray, omega: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Position and heading after ``dt`` s on the circular arc of rate ``omega`` at ``speed``
    from ``position`` (N, 3) heading ``yaw`` (N,); ``z`` is kept."""
    theta = omega * dt
    s = np.sinc(theta / np.pi)  # sin(theta) / theta, 1 at 0
    c = np.sin(0.5 * theta) * np.sinc(theta / (2 * np.pi))  # (1 - cos theta) / theta, 0 at 0
    cos, sin = np.cos(yaw), np.sin(yaw)
    length = speed * dt
    out = position.copy()
    out[:, 0] = position[:, 0] + length * (cos * s - sin * c)
    out[:, 1] = position[:, 1] + length * (sin * s + cos * c)
    return out, wrap_angle(yaw + theta)


@DYNAMICS.register("fixed_wing_planar")
class FixedWingPlanar(Dynamics[FixedWingPlanarConfig]):
    """See the module docstring: the equations, the action modes and what is left out."""

    Config = FixedWingPlanarConfig
    planar = True  # altitude hold: it flies in a planar world
    starts_at_rest = False

    @property
    def action_names(self) -> tuple[str, ...]:
        return ACTION_NAMES[self.config.control]

    @property
    def collision_radius(self) -> float:
        return self.config.radius

    def initial_state(self, position: np.ndarray, yaw: np.ndarray) -> State:
        """Level flight at ``initial_mach`` along ``yaw`` (an aircraft cannot rest)."""
        c = self.config
        position = np.asarray(position, dtype=np.float64).copy()
        yaw = np.asarray(yaw, dtype=np.float64).copy()
        n = position.shape[0]
        speed = np.full(n, c.initial_mach * c.speed_of_sound)
        return {
            "position": position,
            "velocity": _velocity(speed, yaw),
            "yaw": yaw,
            "speed": speed,
            "yaw_rate": np.zeros(n),
            "load_factor": np.ones(n),
        }

    def commanded_speed(self, action: np.ndarray) -> np.ndarray:
        """``v_cmd`` [m/s] of the speed channel (the last one) of ``action`` (N, A)."""
        c = self.config
        a = np.clip(action[:, -1].astype(np.float64), -1.0, 1.0)
        mach = c.mach_min + 0.5 * (a + 1.0) * (c.mach_max - c.mach_min)
        return c.speed_of_sound * mach

    def step(self, state: State, action: np.ndarray, wind: np.ndarray, dt: float) -> State:
        c = self.config
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        position, yaw, speed = state["position"], state["yaw"], state["speed"]
        v_cmd = self.commanded_speed(a)
        decay = np.exp(-dt / c.speed_time_constant)
        speed_next = v_cmd + (speed - v_cmd) * decay
        mean_speed = v_cmd + (speed - v_cmd) * (c.speed_time_constant / dt) * (1.0 - decay)
        if c.control == "turn":
            n = c.n_min + np.abs(a[:, 0]) * (c.n_max - c.n_min)
            omega = np.sign(a[:, 0]) * turn_rate(n, mean_speed, c.gravity)
        else:
            if c.control == "heading":
                target = a[:, 0] * np.pi
            else:
                goal_x = c.goal_center[0] + a[:, 0] * c.goal_scale
                goal_y = c.goal_center[1] + a[:, 1] * c.goal_scale
                target = np.arctan2(goal_y - position[:, 1], goal_x - position[:, 0])
            error = wrap_angle(target - yaw)
            omega_max = turn_rate(np.full_like(error, c.n_max), mean_speed, c.gravity)
            size = np.minimum(
                np.minimum(c.heading_gain * np.abs(error), omega_max), np.abs(error) / dt
            )
            omega = np.sign(error) * size
        position_next, yaw_next = arc(position, yaw, mean_speed, omega, dt)
        return {
            "position": position_next,
            "velocity": _velocity(speed_next, yaw_next),
            "yaw": yaw_next,
            "speed": speed_next,
            "yaw_rate": omega,
            "load_factor": load_factor(omega, mean_speed, c.gravity),
        }

    def position(self, state: State) -> np.ndarray:
        return state["position"]

    def body(self, state: State) -> BodyState:
        return yaw_only_body(state)


def _velocity(speed: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """World velocity (N, 3) of level flight at ``speed`` along ``yaw``."""
    out = np.zeros((speed.shape[0], 3))
    out[:, 0] = speed * np.cos(yaw)
    out[:, 1] = speed * np.sin(yaw)
    return out
