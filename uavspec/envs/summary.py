"""A one-screen, human summary of a compiled spec: what the policy sees, does and is paid for."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from uavspec.spec.models import Spec
from uavspec.spec.study import ScheduleSegment


def _ranges(layout: list[tuple[str, slice]]) -> list[tuple[str, int, int, int]]:
    """Group layout entries by their sensor (the part before the first dot): name, start, stop, n."""
    groups: list[tuple[str, int, int, int]] = []
    for name, where in layout:
        head = name.split(".", 1)[0]
        if groups and groups[-1][0] == head and groups[-1][2] == where.start:
            g = groups[-1]
            groups[-1] = (head, g[1], where.stop, g[3] + 1)
        else:
            groups.append((head, where.start, where.stop, 1))
    return groups


def _schedule_rows(segments: Sequence[ScheduleSegment]) -> list[str]:
    """One line per scheduled path: ``path ~ schedule uniform[5, 5] until 4 episodes, ...``."""
    by_path: dict[str, list[str]] = {}
    for segment in segments:
        if segment.until_episode is not None:
            until = f" until {segment.until_episode} episodes"
        elif segment.until_step is not None:
            until = f" until {segment.until_step} steps"
        else:
            until = " to the end"
        text = f"uniform[{segment.low:g}, {segment.high:g}]{until}"
        by_path.setdefault(segment.path, []).append(text)
    return [f"{path} ~ schedule " + ", ".join(parts) for path, parts in by_path.items()]


def _randomised_lines(spec: Spec) -> list[str]:
    """The parameters drawn per env at each reset, of the spec and of each curriculum stage
    that adds or changes some (stage specs are resolved for this)."""
    from uavspec.envs.randomise import describe_randomised
    from uavspec.envs.stages import spec_for_stage, stage_list

    own = describe_randomised(spec)
    lines = ["randomised per episode: " + ("none" if not own else "")]
    lines += [f"  {row}" for row in own]
    if spec.curriculum is not None:
        for index, stage in enumerate(stage_list(spec)):
            rows = describe_randomised(spec_for_stage(spec, index))
            rows += _schedule_rows(stage.parameter_schedule)
            if rows != own:
                lines.append(f"  stage {stage.name!r}: " + ("none" if not rows else ""))
                lines += [f"    {row}" for row in rows]
    return [line.rstrip() for line in lines]


def describe_spec(spec: Spec, *, layout: bool = False) -> str:
    """The world in words (:func:`~uavspec.envs.scenario_text.describe_world`), then the
    observation size and layout, action space and reward terms of every agent of ``spec``;
    with ``layout`` also every observation component and its index range."""
    from uavspec.envs.compiler import compile_agent
    from uavspec.envs.spaces import compiled_spaces
    from uavspec.rewards._compose import RewardFunction

    lines = [f"spec {spec.name!r} (seed {spec.seed})"]
    if spec.description:
        lines.append(f"  {spec.description.strip().splitlines()[0]}")
    from uavspec.envs.scenario_text import describe_world

    world = describe_world(spec)
    lines += world[:1] + [f"  {line}" for line in world[1:]]
    physics = spec.scenario.physics
    lines.append(
        f"time: dt {physics.dt} s x {physics.action_repeat} = {physics.control_period:g} s per "
        f"decision, at most {spec.termination.max_steps} decisions"
    )
    for index, agent in enumerate(spec.scenario.agents):
        compiled = compile_agent(spec, index)  # no simulator: a spec of several agents too
        spaces = compiled_spaces(compiled, spec.agent_rewards(index))
        rng = np.random.default_rng(spec.seed)
        rewards = RewardFunction(spec.agent_rewards(index), compiled.scene, 1, rng)
        locked = set(spec.actions.locked)
        channels = ", ".join(
            f"{n} (locked)" if n in locked else n for n in compiled.scene.action_names
        )
        lines.append(f"agent {agent.name!r}: {agent.dynamics.kind} dynamics")  # type: ignore[attr-defined]
        choice = agent.goal_choice
        if choice is None:
            lines.append(f"  actions: Box([-1, 1], ({spaces.action_size},)): {channels}")
        else:
            box = [n for n in channels.split(", ") if n != "heading"]
            lines.append(
                f"  actions: Tuple(Discrete({len(choice.goals)}), Box([-1, 1], ({len(box)},))): "
                f"goal ({', '.join(choice.names)}) flown by heading; {', '.join(box)}"
            )
        lines.append(f"  observation: Box(({spaces.observation_size},)) float32")
        for head, start, stop, count in _ranges(list(spaces.observation_layout)):
            lines.append(
                f"    [{start:4d}:{stop:4d}] {head} ({stop - start} values, {count} parts)"
            )
        for sensor in compiled.sensors:
            if getattr(sensor.config, "kind", "") == "rays":
                tags = ", ".join(getattr(sensor.config, "tags", []))
                lines.append(
                    f"    each ray of {sensor.name!r}: one-hot [{tags}], miss, distance/max"
                )
        if layout:
            from uavspec.sensors._pipeline import describe_layout

            lines += [
                "    " + row
                for row in describe_layout(list(spaces.observation_layout)).splitlines()
            ]
        lines.append("  reward terms (weight, objective):")
        for term in rewards.terms:
            cfg = term.config
            lines.append(f"    {term.name:<24} {cfg.weight:>10g}  {cfg.objective or 'main'}")
    lines += _randomised_lines(spec)
    lines.append(
        "algorithms: "
        + (
            ", ".join(a.label + ("" if a.enabled else " (disabled)") for a in spec.algorithms)
            if spec.algorithms
            else "none"
        )
    )
    return "\n".join(lines)
