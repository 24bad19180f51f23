"""Compile one agent of a spec into the parts the batched simulator runs: dynamics, static scene
facts, sensors and the reward function; or every agent, in groups, into a game's
:class:`~uavspec.sim.world.World`. Pure construction, no state."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from uavspec.errors import SpecError
from uavspec.sensors._pipeline import build_sensors
from uavspec.sensors.base import Sensor
from uavspec.sim._jit import Backend
from uavspec.sim.dynamics import DYNAMICS, Dynamics
from uavspec.sim.types import SceneInfo
from uavspec.sim.world import Group, World
from uavspec.spec.models import Spec
from uavspec.spec.scenario import Agent


@dataclass(frozen=True)
class CompiledAgent:
    """Everything static about one agent in one spec."""

    spec: Spec
    agent: Agent
    dynamics: Dynamics[Any]
    scene: SceneInfo
    sensors: list[Sensor]
    locked: np.ndarray  # (A,) bool: channels held at neutral

    @property
    def action_names(self) -> tuple[str, ...]:
        return self.scene.action_names


def scene_info(spec: Spec, agent: Agent, dynamics: Dynamics[Any]) -> SceneInfo:
    scenario = spec.scenario
    world = scenario.world
    return SceneInfo(
        world_shape=world.shape,
        world_x=world.x,
        world_y=world.y,
        world_center=world.center,
        world_radius=world.radius,
        ground=world.ground,
        # a planar world's bodies fly half way up: height readings (position, altitude) are 0
        ceiling=2.0 * world.altitude if world.altitude is not None else world.ceiling,
        target_radius=scenario.target.radius,
        trigger_margin=scenario.obstacles.trigger_margin,
        collision_radius=dynamics.collision_radius,
        action_names=dynamics.action_names,
        control_period=scenario.physics.control_period,
        max_steps=spec.termination.max_steps,
        points=0 if scenario.points is None else scenario.points.count,
        zones=scenario.zone_geometry,
    )


def compile_agent(
    spec: Spec, agent_index: int = 0, *, backend: Backend | None = None
) -> CompiledAgent:
    """Build the static parts of agent ``agent_index``; bad combinations raise SpecError.
    ``backend`` fixes the dynamics' backend (``None``: the one in effect at each step)."""
    agent = spec.scenario.agents[agent_index]
    model = DYNAMICS.get(agent.dynamics.kind)  # type: ignore[attr-defined]
    dynamics = model(agent.dynamics, backend=backend)
    scene = scene_info(spec, agent, dynamics)
    unknown = [name for name in spec.actions.locked if name not in scene.action_names]
    if unknown:
        from uavspec.errors import Problem

        raise SpecError(
            [
                Problem(
                    spec.name,
                    0,
                    0,
                    "actions.locked",
                    f"unknown action channel(s) {unknown}; channels: {list(scene.action_names)}",
                )
            ]
        )
    locked = np.array([name in spec.actions.locked for name in scene.action_names], dtype=bool)
    sensors = build_sensors(list(spec.agent_sensors(agent_index)), scene)
    return CompiledAgent(spec, agent, dynamics, scene, sensors, locked)


def group_agents(spec: Spec) -> list[list[int]]:
    """The agents' indexes in groups: equal dynamics config, sensors and goal choice (so equal
    action channels) share a group, in order of first appearance; each group in scenario order."""
    groups: list[list[int]] = []
    agents = spec.scenario.agents
    for i, agent in enumerate(agents):
        for group in groups:
            first = group[0]
            same_sensors = spec.agent_sensors(first) == spec.agent_sensors(i)
            same_goals = agents[first].goal_choice == agent.goal_choice
            if agents[first].dynamics == agent.dynamics and same_sensors and same_goals:
                group.append(i)
                break
        else:
            groups.append([i])
    return groups


def obstacle_widths(spec: Spec) -> tuple[int, int, int]:
    """The widths every env's obstacle arrays are padded to: cylinders (the fixed ones and
    the most random trees), boxes and spheres."""
    obstacles = spec.scenario.obstacles
    kinds = [o.kind for o in obstacles.fixed]
    return (
        kinds.count("cylinder") + obstacles.count_range[1],
        kinds.count("box"),
        kinds.count("sphere"),
    )


def compile_world(spec: Spec, *, backend: Backend | None = None) -> World:
    """The static parts of a game of ``spec``'s agents (any number): each group compiled once,
    from its first agent (:func:`compile_agent`), and the outcomes."""
    from uavspec.sim.outcomes import build_outcomes

    groups = []
    for indices in group_agents(spec):
        compiled = compile_agent(spec, indices[0], backend=backend)
        names = tuple(spec.scenario.agents[i].name for i in indices)
        groups.append(
            Group(
                names, tuple(indices), compiled.dynamics, compiled.scene, compiled.sensors,
                compiled.locked, spec.scenario.agents[indices[0]].goal_choice,
            )
        )  # fmt: skip
    outcomes = tuple(build_outcomes(list(spec.outcomes)))
    return World(spec, tuple(groups), outcomes, obstacle_widths(spec))
