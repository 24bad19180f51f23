"""Per-episode domain randomisation: the per-env values of a spec's distributions.

:func:`randomised` lists every distribution in a spec by its dotted path (what ``uavspec
validate`` shows). :class:`DomainRandomiser` holds the current value of each parameter the
simulator reads per env (sensor noise and dropout, wind, airframe factors, fixed obstacles'
sizes, boxes' yaw, the named scenario parameters that spawns read) and redraws the randomised ones for
the envs that reset. Each randomised parameter has its own generator, derived from the env seed
and its path, so adding or removing one randomisation moves no other draw (nor the scenario,
wind, noise or reward streams).
"""

from __future__ import annotations

import zlib
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel

from uavspec.sim.placement import fixed_sizes
from uavspec.sim.spawn import PARAMETERS, spawn_parameters
from uavspec.spec.distributions import describe, draw, is_random
from uavspec.spec.models import Spec

if TYPE_CHECKING:
    from uavspec.envs.schedule import ParameterSchedule

_STREAM = 0x6452  # first spawn-key word of every randomisation stream ("dR")


def randomised(model: Any, prefix: str = "") -> list[tuple[str, Any]]:
    """Every distribution inside ``model`` (a spec or part of one) as ``(dotted path, dist)``,
    in field order; list entries by index (the ``--set`` syntax)."""
    if is_random(model):
        return [(prefix, model)]
    items: list[tuple[str, Any]] = []
    if isinstance(model, BaseModel):
        items = [(name, getattr(model, name)) for name in type(model).model_fields]
    elif isinstance(model, list | tuple):
        items = [(str(i), v) for i, v in enumerate(model)]
    elif isinstance(model, dict):
        items = [(str(k), v) for k, v in model.items()]
    found: list[tuple[str, Any]] = []
    for key, value in items:
        found += randomised(value, f"{prefix}.{key}" if prefix else key)
    return found


def describe_randomised(spec: Spec) -> list[str]:
    """One line per randomised parameter: ``path ~ distribution``."""
    return [f"{path} ~ {describe(dist)}" for path, dist in randomised(spec)]


def agent_parameters(spec: Spec, agent_index: int = 0) -> dict[str, Any]:
    """The per-env parameters the simulator reads for agent ``agent_index``, path -> number or
    distribution: each sensor's ``noise_std`` and ``dropout``, the wind's speed, direction and
    gust std, the agent's airframe factors (``mass_scale``, ``thrust_scale``), the fixed
    obstacles' sizes, the boxes' yaw and the named scenario parameters
    (``scenario.parameters.<name>``, which spawns read)."""
    agent = spec.scenario.agents[agent_index]
    prefix = "sensors" if agent.sensors is None else f"scenario.agents.{agent_index}.sensors"
    params: dict[str, Any] = {}
    for k, cfg in enumerate(spec.agent_sensors(agent_index)):
        params[f"{prefix}.{k}.noise_std"] = cfg.noise_std
        params[f"{prefix}.{k}.dropout"] = cfg.dropout
    wind = spec.scenario.wind
    for name in ("speed", "direction_deg", "gust_std"):
        params[f"scenario.wind.{name}"] = getattr(wind, name)
    for name in ("mass_scale", "thrust_scale"):
        params[f"scenario.agents.{agent_index}.{name}"] = getattr(agent, name)
    for i, obstacle in enumerate(spec.scenario.obstacles.fixed):
        for name, value in fixed_sizes(obstacle):
            params[f"scenario.obstacles.fixed.{i}.{name}"] = value
        if obstacle.kind == "box":
            params[f"scenario.obstacles.fixed.{i}.yaw_deg"] = obstacle.yaw_deg
    for name, value in spec.scenario.parameters.items():
        params[f"{PARAMETERS}.{name}"] = value
    return params


def _stream(seed: int, path: str) -> np.random.Generator:
    key = (_STREAM, zlib.crc32(path.encode("utf-8")))
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=key))


class DomainRandomiser:
    """Current per-env values ``values[path]`` (N,) of ``parameters`` (path -> number or
    distribution). A number fills its row once; a distribution is drawn for every env now and
    again for the envs of each :meth:`reset`.

    ``schedule`` (:class:`~uavspec.envs.schedule.ParameterSchedule`) makes each of its paths
    (which must be among ``parameters``) randomised: drawn from the schedule's current
    segment at each reset, from the path's own stream, whatever the spec's value."""

    def __init__(
        self,
        parameters: dict[str, Any],
        num_envs: int,
        seed: int,
        schedule: ParameterSchedule | None = None,
    ) -> None:
        self.parameters = dict(parameters)
        self.schedule = schedule
        scheduled = () if schedule is None else schedule.paths
        unknown = [p for p in scheduled if p not in self.parameters]
        if unknown:
            raise ValueError(
                f"cannot schedule {', '.join(unknown)}: not a per-env parameter of this "
                f"simulator (these are: {', '.join(self.parameters)})"
            )
        self.random = [
            path for path, value in self.parameters.items() if is_random(value) or path in scheduled
        ]
        self._rngs = {path: _stream(seed, path) for path in self.random}
        self.values = {
            path: draw(self._distribution(path), num_envs, self._rngs[path])
            if path in self._rngs
            else np.full(num_envs, float(value))
            for path, value in self.parameters.items()
        }

    def _distribution(self, path: str) -> Any:
        """What ``path`` is drawn from now: the schedule's segment, else the spec's value."""
        if self.schedule is not None and path in self.schedule.paths:
            return self.schedule.distribution(path)
        return self.parameters[path]

    def reset(self, mask: np.ndarray) -> None:
        """Redraw every randomised parameter for the envs where ``mask`` (N,) is true (a
        scheduled one from its current segment, whose index the schedule notes per env)."""
        m = int(np.count_nonzero(mask))
        for path in self.random:
            self.values[path][mask] = draw(self._distribution(path), m, self._rngs[path])
        if self.schedule is not None:
            self.schedule.started(mask)

    def current(self) -> dict[str, np.ndarray]:
        """A copy of the randomised parameters' current values, path -> (N,)."""
        return {path: self.values[path].copy() for path in self.random}


__all__ = [
    "PARAMETERS",
    "DomainRandomiser",
    "agent_parameters",
    "describe_randomised",
    "fixed_sizes",
    "randomised",
    "spawn_parameters",
]
