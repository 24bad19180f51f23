"""The report's "Scenarios" section: the study's world in words, and each curriculum stage
and evaluation scenario with what it changes and one image of a reset (top and side view).

Read from the resolved spec in ``manifest.json``; spec files the evaluation names are read
relative to the run's spec file. Without a manifest (or with a spec this version cannot
read) the section says so in one line instead of failing the report.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from uavspec.errors import SpecError, UavspecError
from uavspec.report.results import MANIFEST_FILE

IMAGE_SIZE = (420, 210)
"""Pixels (width, height) of each scenario image: two panels, small enough for many cells."""


def _plan(manifest: dict[str, Any]) -> Any:
    """The study plan of the manifest's resolved spec."""
    from uavspec.spec.loader import load_spec
    from uavspec.spec.models import Spec
    from uavspec.study.plan import build_plan

    spec = Spec.model_validate(manifest["spec"])
    folder = Path(str(manifest.get("spec_file", "."))).parent
    evaluation = spec.evaluation
    base = None
    if evaluation is not None and evaluation.spec is not None:
        base = load_spec(folder / evaluation.spec)
    bases = {
        cell.name: load_spec(folder / cell.spec)
        for cell in (evaluation.scenarios if evaluation else [])
        if cell.spec is not None
    }
    return build_plan(
        spec, evaluation_base=base, scenario_bases=bases, quick=bool(manifest.get("quick"))
    )


def scenario_section(run_dir: Path, out: Path) -> list[str]:
    """Markdown lines of the section; writes ``out/plots/scenarios/<kind>_<name>.png``."""
    from pydantic import ValidationError

    from uavspec.envs.scenario_text import describe_world
    from uavspec.study.scenario_cells import draw_cell, study_cells

    path = Path(run_dir) / MANIFEST_FILE
    if not path.is_file():
        return []
    lines = ["## Scenarios", ""]
    try:
        plan = _plan(json.loads(path.read_text(encoding="utf-8")))
        cells = study_cells(plan)
    except (KeyError, OSError, ValidationError, SpecError, UavspecError) as error:
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        return [*lines, f"The run's spec could not be read again: {first}", ""]
    lines += ["The world of the spec:", ""]
    lines += [f"- {line}" for line in describe_world(plan.spec)]
    lines += ["", "Each stage against the spec, each evaluation scenario against the last "
              "stage; the image is one reset (a scenario: its evaluation's first episode).", ""]  # fmt: skip
    for cell in cells:
        title = f"{cell.kind} {cell.name}" + (f" ({cell.note})" if cell.note else "")
        lines += [f"### {title}", ""]
        lines += [f"- `{change}`" for change in cell.changes] or ["- no changes"]
        image = out / "plots" / "scenarios" / f"{cell.kind}_{cell.name}.png"
        draw_cell(cell, image, size=IMAGE_SIZE)
        lines += ["", f"![{cell.kind} {cell.name}]({image.relative_to(out).as_posix()})", ""]
    return lines


__all__ = ["IMAGE_SIZE", "scenario_section"]
