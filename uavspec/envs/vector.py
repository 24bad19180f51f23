"""A natively batched ``gymnasium.vector.VectorEnv`` over :class:`~uavspec.envs.core.BatchedSim`.

Autoreset follows gymnasium 1.x: ``NEXT_STEP`` (the default) resets a finished env on the next
``step`` call, whose action for it is ignored and whose reward is 0; ``SAME_STEP`` resets at once
and returns the last observation in ``infos["final_obs"]`` (masked by ``infos["_final_obs"]``).

``infos`` carries, every step: ``reward_terms`` (name -> (N,) weighted contribution; they sum to
the reward), ``reward_vector`` (N, K) per objective and ``outcome`` (N,) names ("running" while
an episode goes on); at the end of an episode, ``episode`` with ``r`` (return), ``l`` (length),
``success`` and ``outcome``, masked by ``_episode``, and, when the spec randomises parameters
per episode, ``randomised`` (dotted path -> (N,) value the ending episode drew; the reset's
``infos["randomised"]`` holds the first episodes' values). With a ``schedule`` (a stage's
``parameter_schedule``, :mod:`uavspec.envs.schedule`) the scheduled paths are among the
randomised ones and ``episode`` also holds ``schedule`` (path -> (N,) the segment index the
ending episode was drawn from; the counts are ``env.sim.schedule.episodes`` / ``.steps``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv

from uavspec.envs.core import BatchedSim
from uavspec.sim.types import OUTCOMES
from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment

_SUCCESS = OUTCOMES.index("success")


class UavVectorEnv(VectorEnv):
    """N envs of one spec stepped as arrays; see the module docstring for ``infos``."""

    def __init__(
        self,
        spec: Spec,
        num_envs: int,
        *,
        seed: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        schedule: Sequence[ScheduleSegment] = (),
    ) -> None:
        self.uav_spec = spec
        self.num_envs = num_envs
        self._seed = spec.seed if seed is None else seed
        self.parameter_schedule = tuple(schedule)
        self.sim = BatchedSim(spec, num_envs, self._seed, schedule=self.parameter_schedule)
        mode = AutoresetMode(autoreset_mode)
        if mode == AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode must be NEXT_STEP or SAME_STEP, but got DISABLED")
        self.autoreset_mode = mode
        self.metadata = {"autoreset_mode": mode, "render_modes": ["rgb_array"], "render_fps": 10}
        self.render_mode = render_mode
        d, a = self.sim.observation_size, self.sim.action_size
        low, high = self.sim.observation_low, self.sim.observation_high
        self.single_observation_space = gymnasium.spaces.Box(low, high, (d,), np.float32)
        self.single_action_space = gymnasium.spaces.Box(-1.0, 1.0, (a,), np.float32)
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_layout = self.sim.observation_layout
        self.action_names = self.sim.scene.action_names
        self._needs_reset = np.zeros(num_envs, dtype=bool)
        self._return = np.zeros(num_envs)
        self._length = np.zeros(num_envs, dtype=np.int64)
        # infos["outcome"] of a step that ends no episode (a copy each step)
        self._running_names = self.sim.outcome_names(np.zeros(num_envs, dtype=np.int64))

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is not None:
            if not isinstance(seed, int):
                raise ValueError("UavVectorEnv takes one int seed for the whole batch")
            self.sim = BatchedSim(
                self.uav_spec, self.num_envs, seed, schedule=self.parameter_schedule
            )
        obs = self.sim.reset()
        self._needs_reset[:] = False
        self._return[:] = 0.0
        self._length[:] = 0
        infos: dict[str, Any] = {}
        randomised = self.sim.randomised()
        if randomised:
            infos["randomised"] = randomised
        if self.sim.schedule is not None:
            infos["schedule"] = self.sim.scheduled()
        return obs, infos

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        pending = self._needs_reset
        any_pending = bool(np.count_nonzero(pending))  # ndarray.any's wrapper costs more
        result = self.sim.step(actions)
        # the step's arrays are the sim's fresh ones (it keeps none of them): no copies
        reward, terminated, truncated = result.reward, result.terminated, result.truncated
        obs = result.observation
        terms, vector = result.reward_terms, result.reward_vector  # fresh arrays every step
        if any_pending:  # NEXT_STEP: these envs start over instead of stepping
            obs[pending] = self.sim.reset_rows(pending)  # their rows alone, into obs
            reward, terminated, truncated = reward.copy(), terminated.copy(), truncated.copy()
            reward[pending], terminated[pending], truncated[pending] = 0.0, False, False
            self._return[pending], self._length[pending] = 0.0, 0
            live = ~pending
            self._return[live] += reward[live]
            self._length[live] += 1
            terms = {k: np.where(pending, 0.0, v) for k, v in terms.items()}
            vector = np.where(pending[:, None], 0.0, vector)
        else:  # every env stepped: the same additions, without the masks
            self._return += reward
            self._length += 1
        done = terminated | truncated
        any_done = bool(np.count_nonzero(done))
        infos: dict[str, Any] = {"reward_terms": terms, "reward_vector": vector}
        if not any_done:
            infos["outcome"] = self._running_names.copy()
            if self.autoreset_mode == AutoresetMode.SAME_STEP:
                self._needs_reset[:] = False
            else:
                self._needs_reset = done
            return obs, reward, terminated, truncated, infos
        outcome = np.where(done, result.outcome, 0)
        infos["outcome"] = self.sim.outcome_names(outcome)
        infos["episode"] = {
            "r": np.where(done, self._return, 0.0),
            "l": np.where(done, self._length, 0),
            "success": done & (outcome == _SUCCESS),
            "outcome": self.sim.outcome_names(outcome),
        }
        randomised = self.sim.randomised()  # before SAME_STEP resets: the ending episodes'
        if randomised:
            infos["episode"]["randomised"] = randomised
        if self.sim.schedule is not None:  # the segment each ending episode was drawn from
            infos["episode"]["schedule"] = self.sim.scheduled()
        infos["_episode"] = done
        self._return[done], self._length[done] = 0.0, 0
        if self.autoreset_mode == AutoresetMode.SAME_STEP:
            infos["final_obs"] = obs.copy()
            infos["_final_obs"] = done
            obs[done] = self.sim.reset_rows(done)
            self._needs_reset[:] = False
        else:
            self._needs_reset = done
        return obs, reward, terminated, truncated, infos

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        if self.render_mode != "rgb_array" or self.sim.frame is None:
            return None
        from uavspec.envs.render import render_scene

        return render_scene(self.sim.scene, self.sim.frame, env_index=0)
