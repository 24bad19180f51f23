"""Per-episode parameter schedules: a curriculum stage's ``parameter_schedule`` in an env.

Each scheduled path (a per-env parameter of :mod:`uavspec.envs.randomise`, such as a named
scenario parameter ``scenario.parameters.R``) is drawn per env at each episode start uniformly
from its current segment's ``[low, high]``. The segments of a path follow each other in the
order of the schedule; a segment is current until the env's count of finished episodes
(summed over its N envs) reaches its ``until_episode``, or its count of env steps (summed over
the envs, one per env and step of a running episode) reaches its ``until_step``; the last
segment of a path runs to the end. The env counts (:meth:`ParameterSchedule.record`), so an
episode drawn after the k-th finished one uses the segment current at count k.

>>> schedule = ParameterSchedule(stage.parameter_schedule, num_envs=8)
>>> schedule.segment("scenario.parameters.R"), schedule.episodes
(0, 0)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from uavspec.spec.distributions import UniformDist
from uavspec.spec.study import ScheduleSegment


class ParameterSchedule:
    """The segments of each scheduled path, the counts that switch them and, per env, the
    segment its current episode was drawn from (see the module docstring)."""

    def __init__(self, segments: Sequence[ScheduleSegment], num_envs: int) -> None:
        self.segments: dict[str, list[ScheduleSegment]] = {}
        for segment in segments:
            self.segments.setdefault(segment.path, []).append(segment)
        self.paths: tuple[str, ...] = tuple(self.segments)
        self.num_envs = num_envs
        self.episodes = 0
        """Finished episodes, summed over the envs."""
        self.steps = 0
        """Env steps of running episodes, summed over the envs."""
        self.drawn_from = {p: np.zeros(num_envs, dtype=np.int64) for p in self.paths}
        """Path -> (N,) the segment index each env's current episode was drawn from."""

    def _passed(self, segment: ScheduleSegment) -> bool:
        if segment.until_episode is not None:
            return self.episodes >= segment.until_episode
        if segment.until_step is not None:
            return self.steps >= segment.until_step
        return False

    def segment(self, path: str) -> int:
        """The index (among ``path``'s segments) of its current segment."""
        segments = self.segments[path]
        for j, segment in enumerate(segments[:-1]):
            if not self._passed(segment):
                return j
        return len(segments) - 1

    def distribution(self, path: str) -> UniformDist:
        """What ``path`` is drawn from now: uniform on the current segment's ``[low, high]``."""
        segment = self.segments[path][self.segment(path)]
        return UniformDist(low=segment.low, high=segment.high)

    def started(self, mask: np.ndarray) -> None:
        """Episodes start in the envs of ``mask`` (N,), drawn from the current segments."""
        for path in self.paths:
            self.drawn_from[path][mask] = self.segment(path)

    def record(self, episodes: int, steps: int) -> None:
        """Count ``episodes`` more finished episodes and ``steps`` more env steps."""
        self.episodes += int(episodes)
        self.steps += int(steps)

    def info(self) -> dict[str, Any]:
        """``episodes``, ``steps`` and, per path, ``segment`` (the current index) and its
        ``low`` / ``high``: what the env reports and the trainers log."""
        out: dict[str, Any] = {"episodes": self.episodes, "steps": self.steps}
        for path in self.paths:
            j = self.segment(path)
            segment = self.segments[path][j]
            out[path] = {"segment": j, "low": segment.low, "high": segment.high}
        return out

    def current(self) -> dict[str, np.ndarray]:
        """Path -> (N,) a copy of the segment index each env's episode was drawn from."""
        return {p: v.copy() for p, v in self.drawn_from.items()}


def schedule_of(
    segments: Sequence[ScheduleSegment] | None, num_envs: int
) -> ParameterSchedule | None:
    """A schedule of ``segments`` (None when there are none)."""
    return ParameterSchedule(segments, num_envs) if segments else None


__all__ = ["ParameterSchedule", "schedule_of"]
