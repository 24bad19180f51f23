"""The worlds of a study, each described and drawable: every curriculum stage and every
evaluation scenario (a *cell*), with what it changes in words.

A stage's changes are against the spec itself (stage overrides apply to it); an evaluation
scenario's against the last stage, the world its policy was selected in. The drawn reset of
a stage is env 0 of its spec's seed; of a scenario, its evaluation's episode 0 (the first
layout of a scenario with fixed layouts, the run's evaluation seed and envs), so the image
shows a world the final evaluation really met. ``uavspec validate`` prints the cells,
the run report shows them with one image each (:mod:`uavspec.report.scenarios`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

from uavspec.envs.scenario_text import describe_changes
from uavspec.envs.stages import apply_to_spec, spec_for_stage
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec
from uavspec.study.final import scenario_envs
from uavspec.study.plan import EVALUATION_SEED_OFFSET, Plan
from uavspec.study.replay import episode_run


@dataclass(frozen=True)
class Cell:
    """One world of the study: a stage or an evaluation scenario."""

    kind: Literal["stage", "scenario"]
    name: str
    spec: Spec
    """The world as the drawn reset meets it (a scenario's first layout seed set)."""
    seed: int
    num_envs: int
    changes: list[str]
    """``path: old -> new`` against the spec (a stage) or the last stage (a scenario)."""
    note: str
    """Episodes, layouts and set of a scenario; empty for a stage."""


def evaluation_bases(spec: Spec, info: Any) -> tuple[Spec | None, dict[str, Spec]]:
    """The loaded ``evaluation.spec`` and each scenario's ``spec`` file (read relative to
    the file that names it; ``info`` is the loader's source info of ``spec``)."""
    base = None
    scenario_bases: dict[str, Spec] = {}
    if spec.evaluation is not None and spec.evaluation.spec is not None:
        where = info.sources.problem(("evaluation", "spec"), "")
        base = load_spec(Path(where.file).parent / spec.evaluation.spec)
    for index, cell in enumerate(spec.evaluation.scenarios if spec.evaluation else []):
        if cell.spec is not None:
            where = info.sources.problem(("evaluation", "scenarios", index, "spec"), "")
            scenario_bases[cell.name] = load_spec(Path(where.file).parent / cell.spec)
    return base, scenario_bases


def evaluation_seed(plan: Plan) -> int:
    """The env seed of the run's final evaluation: ``evaluation.seed``, else spec seed + 1."""
    seed = plan.evaluation.seed
    return plan.spec.seed + EVALUATION_SEED_OFFSET if seed is None else seed


def study_cells(plan: Plan, overrides: dict[str, Any] | None = None) -> list[Cell]:
    """Every stage, then every evaluation scenario of ``plan``; ``overrides`` (``--set``)
    applied last to each, as ``evaluate`` and ``render`` apply them."""
    overrides = dict(overrides or {})
    spec = plan.spec
    cells: list[Cell] = []
    stage_specs = []
    for index, stage in enumerate(plan.stages):
        world = spec_for_stage(spec, index) if spec.curriculum is not None else spec
        world = apply_to_spec(world, overrides, "--set")
        stage_specs.append(world)
        cells.append(
            Cell("stage", stage.name, world, world.seed, 1, describe_changes(spec, world), "")
        )
    last = stage_specs[-1] if stage_specs else spec
    seed = evaluation_seed(plan)
    for scenario in plan.scenarios:
        world = apply_to_spec(scenario.spec, overrides, "--set")
        planned = replace(scenario, spec=world)
        run = episode_run(
            planned, seed=seed, num_envs=scenario_envs(plan.evaluation, planned), episode=0
        )
        layouts = (
            f", {scenario.layouts} fixed layouts of {scenario.episodes // scenario.layouts} episodes"
            if scenario.layouts
            else ""
        )
        note = f"{scenario.episodes} episodes{layouts}, {scenario.set} set, seed {seed}"
        changes = describe_changes(last, world)
        cells.append(
            Cell("scenario", scenario.name, run.spec, run.seed, run.num_envs, changes, note)
        )
    return cells


def describe_cells(cells: list[Cell]) -> list[str]:
    """The cells as text: a heading line per cell, its changes indented below."""
    lines: list[str] = []
    for cell in cells:
        head = f"{cell.kind} {cell.name!r}" + (f" ({cell.note})" if cell.note else "")
        against = "the spec" if cell.kind == "stage" else "the last stage"
        if not cell.changes:
            lines.append(f"{head}: as {against}")
            continue
        lines.append(f"{head}, against {against}:")
        lines += [f"  {change}" for change in cell.changes]
    return lines


def draw_cell(cell: Cell, path: Path, *, size: tuple[int, int] = (480, 240)) -> Path:
    """A PNG of the cell's drawn reset (top and side view, env 0); returns ``path``."""
    from uavspec.envs.factory import make_vec_env
    from uavspec.envs.game import BatchedGame
    from uavspec.envs.render import render_scene, save_animation
    from uavspec.spec._game_checks import is_game

    if is_game(cell.spec):  # the first agent's view, the others as squares
        game = BatchedGame(cell.spec, cell.num_envs, seed=cell.seed)
        game.reset()
        image = render_scene(game.world.groups[0].scene, game.frames[0], env_index=0, size=size)
        return save_animation([image], path)
    env = make_vec_env(cell.spec, cell.num_envs, seed=cell.seed)
    try:
        env.reset()
        frame = env.sim.frame
        if frame is None:
            raise RuntimeError("the env has no frame after reset()")
        image = render_scene(env.sim.scene, frame, env_index=0, size=size)
    finally:
        env.close()
    return save_animation([image], path)


__all__ = [
    "Cell",
    "describe_cells",
    "draw_cell",
    "evaluation_bases",
    "evaluation_seed",
    "study_cells",
]
