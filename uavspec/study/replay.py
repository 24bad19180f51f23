"""Replay one episode of an evaluation, frame by frame, exactly as the evaluation ran it.

:func:`~uavspec.study.evaluate.run_episodes` steps ``N`` envs at once and records episodes
slot-major: episode ``k`` is the ``k // N``-th episode of env ``k % N``. Its start, target and
layout depend on the whole batch (resets draw from the batch's generators), so the replay
steps the same batch with the same policy and keeps the frames of that one env and episode.
A scenario with fixed layouts runs each layout as its own batch
(:mod:`uavspec.study.scenarios`); :func:`episode_run` finds the batch that holds episode ``k``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from uavspec.envs.stages import apply_to_spec
from uavspec.envs.vector import UavVectorEnv
from uavspec.sim.types import OUTCOMES, Frame
from uavspec.spec.models import Spec
from uavspec.study.evaluate import ActFn
from uavspec.study.plan import PlannedScenario
from uavspec.study.scenarios import LAYOUT_SEED_PATH, layout_seeds

Draw = Callable[[Frame, int, np.ndarray], np.ndarray]
"""(frame, env index, trail (T, 3) m) -> (H, W, 3) uint8 image."""


@dataclass(frozen=True)
class EpisodeRun:
    """The batch an evaluation ran episode ``k`` in: its spec, env seed, envs and the index
    of the episode among that batch's episodes."""

    spec: Spec
    seed: int
    num_envs: int
    episode: int


@dataclass
class Replay:
    """The drawn frames of one episode (the reset frame first) and how it ended."""

    images: list[np.ndarray]
    outcome: str
    length: int
    total_return: float


def episode_run(scenario: PlannedScenario, *, seed: int, num_envs: int, episode: int) -> EpisodeRun:
    """The batch of :func:`~uavspec.study.scenarios.evaluate_scenario` (evaluation seed
    ``seed``, ``num_envs`` envs) that holds the scenario's episode ``episode``."""
    if not 0 <= episode < scenario.episodes:
        raise ValueError(
            f"episode must be in [0, {scenario.episodes}) for scenario {scenario.name!r}, "
            f"but got episode={episode}"
        )
    if scenario.layouts is None:
        return EpisodeRun(scenario.spec, seed, num_envs, episode)
    per = scenario.episodes // scenario.layouts
    layout, env_seed = layout_seeds(seed, scenario.name, scenario.layouts)[episode // per]
    where = f"evaluation.scenarios.{scenario.name}"
    spec = apply_to_spec(scenario.spec, {LAYOUT_SEED_PATH: layout}, where)
    return EpisodeRun(spec, env_seed, min(num_envs, per), episode % per)


def replay_episode(
    env: UavVectorEnv, act: ActFn, episode: int, draw: Draw, *, max_frames: int
) -> Replay:
    """Step ``env`` from its reset as ``run_episodes`` does and draw episode ``episode``
    (slot-major over the envs), at most ``max_frames`` steps after its first frame; the
    outcome is ``running`` when the episode is cut there."""
    n = env.num_envs
    target, slot = episode % n, episode // n
    obs, _ = env.reset()
    sim = env.sim
    finished = 0  # episodes env `target` has finished
    trail = [sim.dynamics.body(sim.state).position[target].copy()]
    images = [draw(sim.current_frame, target, np.array(trail))] if slot == 0 else []
    ret, length = 0.0, 0
    while True:
        result = sim.step(np.clip(act(obs), -1.0, 1.0))
        done = result.terminated | result.truncated
        if finished == slot:
            trail.append(sim.dynamics.body(sim.state).position[target].copy())
            images.append(draw(sim.current_frame, target, np.array(trail)))
            ret, length = ret + float(result.reward[target]), length + 1
            if done[target]:
                return Replay(images, OUTCOMES[int(result.outcome[target])], length, ret)
            if length >= max_frames:
                return Replay(images, "running", length, ret)
        obs = result.observation
        if done.any():
            obs = obs.copy()
            obs[done] = sim.reset(done)[done]
            if done[target]:
                finished += 1
                if finished == slot:
                    trail = [sim.dynamics.body(sim.state).position[target].copy()]
                    images = [draw(sim.current_frame, target, np.array(trail))]


__all__ = ["EpisodeRun", "Replay", "episode_run", "replay_episode"]
