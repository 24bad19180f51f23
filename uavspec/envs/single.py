"""A standard ``gymnasium.Env`` for one episode at a time: a batch of one."""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

from uavspec.envs.core import BatchedSim
from uavspec.spec.models import Spec


class UavEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """One env of ``spec``. ``info`` holds ``reward_terms`` (name -> weighted float, they sum to
    the reward), ``reward_vector`` and ``outcome`` (success, crash_ground, crash_obstacle,
    out_of_bounds, timeout; "running" mid-episode)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012

    def __init__(self, spec: Spec, *, seed: int | None = None, render_mode: str | None = None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', but got {render_mode!r}")
        self.uav_spec = spec
        self.render_mode = render_mode
        self._seed = spec.seed if seed is None else seed
        self.sim = BatchedSim(spec, 1, self._seed)
        d, a = self.sim.observation_size, self.sim.action_size
        low, high = self.sim.observation_low, self.sim.observation_high
        self.observation_space = gymnasium.spaces.Box(low, high, (d,), np.float32)
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, (a,), np.float32)
        self.observation_layout = self.sim.observation_layout
        self.action_names = self.sim.scene.action_names
        self._trail: list[np.ndarray] = []

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self.sim = BatchedSim(self.uav_spec, 1, seed)
        obs = self.sim.reset()
        self._trail = [self._position()]
        return obs[0], {"outcome": "running"}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        result = self.sim.step(np.asarray(action, dtype=np.float64)[None, :])
        self._trail.append(self._position())
        info = {
            "reward_terms": {k: float(v[0]) for k, v in result.reward_terms.items()},
            "reward_vector": result.reward_vector[0].copy(),
            "outcome": str(self.sim.outcome_names(result.outcome)[0]),
        }
        return (
            result.observation[0],
            float(result.reward[0]),
            bool(result.terminated[0]),
            bool(result.truncated[0]),
            info,
        )

    def _position(self) -> np.ndarray:
        return np.asarray(self.sim.dynamics.body(self.sim.state).position[0]).copy()

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array" or self.sim.frame is None:
            return None
        from uavspec.envs.render import render_scene

        return render_scene(
            self.sim.scene, self.sim.frame, env_index=0, trail=np.array(self._trail)
        )
