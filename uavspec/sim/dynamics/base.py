"""The contract of a dynamics model: pure batched functions over an explicit state dict."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar, Generic, TypeVar

import numpy as np

from uavspec.sim import _jit
from uavspec.sim._jit import Backend
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, State
from uavspec.spec.base import StrictModel

ConfigT = TypeVar("ConfigT", bound=StrictModel)


class Dynamics(ABC, Generic[ConfigT]):
    """A flight model. Actions are in [-1, 1] per named channel; the model maps them to commands.

    Subclasses set ``Config`` (a StrictModel with ``kind: Literal[...]``) and register with
    ``@DYNAMICS.register("kind")``. Every method is pure: no hidden RNG, no mutation of inputs.

    ``backend`` (``"numba"`` or ``"numpy"``) fixes which implementation this instance's step
    runs, where a model has both; ``None`` (the default) follows the one in effect at each call
    (:func:`uavspec.sim._jit.backend`: process-wide, or a simulator's scope).
    """

    Config: ClassVar[type[StrictModel]]
    starts_at_rest: ClassVar[bool] = True
    """Whether :meth:`initial_state` is at rest (zero velocity); aircraft that cannot hover
    (``fixed_wing_planar``) start in level flight along their heading instead."""
    planar: ClassVar[bool] = False
    """Whether the model never leaves its start height (what a ``planar`` world needs)."""

    def __init__(self, config: ConfigT, *, backend: Backend | None = None) -> None:
        self.config = config
        self.chosen_backend: Backend | None = None if backend is None else _jit.checked(backend)

    @property
    def backend(self) -> Backend:
        """The backend a step runs now: the instance's choice, else the one in effect."""
        return _jit.resolve(self.chosen_backend)

    @property
    @abstractmethod
    def action_names(self) -> tuple[str, ...]:
        """Names of the action channels, in order (e.g. ``("vx", "vy", "vz", "yaw_rate")``)."""

    @property
    @abstractmethod
    def collision_radius(self) -> float:
        """Radius of the sphere that stands for the airframe in collisions [m]."""

    @abstractmethod
    def initial_state(self, position: np.ndarray, yaw: np.ndarray) -> State:
        """Rest state at ``position`` (N, 3) m with heading ``yaw`` (N,) rad, level, hovering
        where the model can hover (rotors spun up to hover thrust); models with
        ``starts_at_rest = False`` fly level along ``yaw`` at their initial speed."""

    @abstractmethod
    def step(self, state: State, action: np.ndarray, wind: np.ndarray, dt: float) -> State:
        """One integration step of ``dt`` seconds; ``action`` (N, A) in [-1, 1], ``wind`` (N, 3)
        air velocity in m/s (world). Returns a new state dict."""

    def step_repeated(
        self, state: State, action: np.ndarray, winds: np.ndarray, dt: float
    ) -> State:
        """``winds.shape[0]`` consecutive :meth:`step` calls of ``dt`` s under a held
        ``action``, call ``k`` with air velocity ``winds[k]`` (R, N, 3)."""
        return self.step_path(state, action, winds, dt)[0]

    def step_path(
        self, state: State, action: np.ndarray, winds: np.ndarray, dt: float
    ) -> tuple[State, np.ndarray]:
        """:meth:`step_repeated` and the path it flew: the positions (R, N, 3) after each of
        the ``R = winds.shape[0]`` steps (what swept collision tests read). Models may override
        it with a fused version that gives the same numbers."""
        path = np.empty((winds.shape[0], *np.shape(self.position(state))))
        for k, wind in enumerate(winds):
            state = self.step(state, action, wind, dt)
            path[k] = self.position(state)
        return state, path

    def position(self, state: State) -> np.ndarray:
        """(N, 3) position [m] of ``state``: ``body(state).position`` without the rest of the
        body (models whose state holds it override this)."""
        return self.body(state).position

    @abstractmethod
    def body(self, state: State) -> BodyState:
        """Rigid-body view of ``state``."""

    def body_rows(self, state: State, previous: BodyState, rows: np.ndarray) -> BodyState:
        """:meth:`body` of ``state``, given ``previous``, the body of a state equal to it but in
        the ``rows`` (M,) int (a reset of some envs): models whose body costs more than a view
        derive those rows only (the same numbers). This one derives every row."""
        return self.body(state)


def yaw_only_body(state: State) -> BodyState:
    """The body of a model whose attitude is its heading alone (``yaw`` (N,) [rad], turning at
    ``yaw_rate`` (N,) [rad/s]): level, with body rates ``(0, 0, yaw_rate)``."""
    omega = np.zeros((state["yaw"].shape[0], 3))
    omega[:, 2] = state["yaw_rate"]
    return BodyState(
        position=state["position"],
        velocity=state["velocity"],
        attitude=quat_from_yaw(state["yaw"]),
        angular_velocity=omega,
    )
