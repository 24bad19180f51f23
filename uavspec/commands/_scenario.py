"""The scenario a command runs, chosen as ``evaluate`` and ``render`` choose it.

Either the spec (or its curriculum ``--stage``), or a named scenario of the spec's evaluation
set (``--scenario``). ``--set`` overrides always apply last: over the stage's or the
scenario's own overrides. ``validate`` loads the spec with the same overrides, so the same
``--set`` on ``validate``, ``evaluate`` and ``render`` gives the same world.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from uavspec.errors import UavspecError

if TYPE_CHECKING:  # the CLI imports every command module: keep torch out of its start
    from uavspec.spec.models import Spec
    from uavspec.study.plan import Plan, PlannedScenario


def add_scenario_arguments(parser: argparse.ArgumentParser) -> None:
    """``--stage``, ``--scenario NAME`` and ``--quick``."""
    parser.add_argument("--stage", default=None, help="curriculum stage name or index")
    parser.add_argument(
        "--scenario",
        default=None,
        metavar="NAME",
        help="a scenario of the spec's evaluation set (`evaluation` without a set), with its "
        "layouts and the seed and envs of the run's final evaluation",
    )
    parser.add_argument(
        "--quick", action="store_true", help="with --scenario: the scenario of a --quick run"
    )


def stage_spec(path: str | Path, stage: str | int | None, overrides: dict[str, Any]) -> Spec:
    """The spec at ``path`` (or its ``stage``), ``overrides`` applied last."""
    from uavspec.envs.stages import apply_to_spec, spec_for_stage
    from uavspec.spec.loader import load_spec

    spec = load_spec(path, overrides)  # --set problems shown with their marks
    if stage is not None:  # the stage's overrides, then --set again over them
        spec = apply_to_spec(spec_for_stage(spec, stage), overrides, "--set")
    return spec


def evaluation_scenario(
    path: str | Path, name: str, overrides: dict[str, Any], *, quick: bool = False
) -> tuple[Plan, PlannedScenario]:
    """The study plan of ``path`` and its evaluation scenario ``name``, ``overrides`` applied
    to the study as ``uavspec run --set`` does (so ``--set seed=S`` gives the run's evaluation
    seed) and again over the scenario's own; UavspecError with a did-you-mean for an unknown
    name."""
    from dataclasses import replace

    from uavspec.envs.stages import apply_to_spec
    from uavspec.errors import did_you_mean
    from uavspec.study.runner import load_plan

    plan = load_plan(path, overrides or None, quick=quick)
    names = [s.name for s in plan.scenarios]
    if name not in names:
        raise UavspecError(
            f"no evaluation scenario {name!r}{did_you_mean(name, names)} "
            f"(scenarios of {path}: {', '.join(names)})"
        )
    scenario = plan.scenario(name)
    return plan, replace(scenario, spec=apply_to_spec(scenario.spec, overrides, "--set"))


def evaluation_seed(plan: Plan) -> int:
    """The env seed of the run's final evaluation: ``evaluation.seed``, else spec seed + 1."""
    from uavspec.study.scenario_cells import evaluation_seed as seed_of

    return seed_of(plan)


__all__ = ["add_scenario_arguments", "evaluation_scenario", "evaluation_seed", "stage_spec"]
