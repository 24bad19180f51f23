"""The observation and action layout of one agent of a spec, known without a simulator.

Everything here follows from the compiled spec (:func:`~uavspec.envs.compiler.compile_agent`):
the sensors' components, widths, stacks and bounds, the objective weights the reward appends,
and the dynamics' action channels. Nothing is stepped and no per-env array is allocated, so
load-time checks (a curriculum's stages keep the first stage's spaces) can ask for it, and
:class:`~uavspec.envs.core.BatchedSim` takes its own layout from here (the two cannot drift).

Observation order: the sensors' readings (:mod:`uavspec.sensors._pipeline`), then one
``objective_weight.<objective>`` element per observed objective weight, each in [0, 1]
(sampled weights are normalised to sum to 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uavspec.envs.compiler import CompiledAgent, compile_agent
from uavspec.rewards._compose import observed_objectives
from uavspec.sensors._pipeline import observation_bounds, observation_layout
from uavspec.sim.goals import box_channels
from uavspec.spec.models import Spec
from uavspec.spec.task import Rewards

WEIGHT_PREFIX = "objective_weight."
"""Name prefix of the observed objective weights in the layout."""


@dataclass(frozen=True)
class AgentSpaces:
    """The observation and action spaces of one agent, by name."""

    observation_layout: tuple[tuple[str, slice], ...]  # (full name, slice), in order
    observation_low: np.ndarray  # (D,) float32
    observation_high: np.ndarray  # (D,) float32
    action_names: tuple[str, ...]  # (A,) the dynamics' channels, each in [-1, 1]
    weights_size: int  # trailing observed objective weights (part of D)
    goals: tuple[str, ...] = ()  # a goal choice's K goal names (a tuple action); () for a Box

    @property
    def box_names(self) -> tuple[str, ...]:
        """The channels of the action's Box: every dynamics channel, or those other than
        ``heading`` with a goal choice (:mod:`uavspec.sim.goals`)."""
        return box_channels(self.action_names) if self.goals else self.action_names

    @property
    def observation_size(self) -> int:
        """D, the observation's width."""
        return int(self.observation_low.shape[0])

    @property
    def action_size(self) -> int:
        """A, the width of the (flat) action: the Box's channels, or a goal index and the
        Box's C channels with a goal choice (A = 1 + C)."""
        return len(self.box_names) + (1 if self.goals else 0)


def compiled_spaces(
    compiled: CompiledAgent, rewards: Rewards, goals: tuple[str, ...] = ()
) -> AgentSpaces:
    """The spaces of a compiled agent whose reward is ``rewards`` (``goals``: a goal choice's
    goal names)."""
    sensors = compiled.sensors
    low, high = observation_bounds(sensors)
    layout = observation_layout(sensors)
    weights = observed_objectives(rewards)
    start = int(low.shape[0])
    layout += [
        (f"{WEIGHT_PREFIX}{name}", slice(start + i, start + i + 1))
        for i, name in enumerate(weights)
    ]
    k = len(weights)
    return AgentSpaces(
        observation_layout=tuple(layout),
        observation_low=np.concatenate([low, np.zeros(k, np.float32)]),
        observation_high=np.concatenate([high, np.ones(k, np.float32)]),
        action_names=compiled.action_names,
        weights_size=k,
        goals=goals,
    )


def agent_spaces(spec: Spec, agent_index: int = 0) -> AgentSpaces:
    """The spaces of agent ``agent_index`` of ``spec``; bad combinations raise ``SpecError``
    as :func:`~uavspec.envs.compiler.compile_agent` does."""
    return compiled_spaces(compile_agent(spec, agent_index), spec.agent_rewards(agent_index))


__all__ = ["WEIGHT_PREFIX", "AgentSpaces", "agent_spaces", "compiled_spaces"]
