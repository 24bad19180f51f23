"""Resolve a curriculum stage: the base spec with the stage's dotted-path overrides applied.

Stage overrides are checked when the spec is loaded (each problem at the stage's line, see
:mod:`uavspec.spec._study_checks`); here a stage of an already valid spec is applied and
re-validated. A spec without a curriculum has one stage, ``main`` (the spec itself).
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from uavspec.errors import Problem, SpecError, did_you_mean
from uavspec.spec.models import Spec
from uavspec.spec.study import Stage, stages_of


def stage_list(spec: Spec) -> list[Stage]:
    """The stages of ``spec`` in order (``[main]`` without a curriculum)."""
    return stages_of(spec.curriculum)


def stage_index(spec: Spec, stage: str | int) -> int:
    """The index of ``stage`` (a name, an index or an index as text); SpecError if unknown."""
    names = [s.name for s in stage_list(spec)]
    if isinstance(stage, int) or stage.isdigit():
        index = int(stage)
        if 0 <= index < len(names):
            return index
        message = f"stage index must be in 0..{len(names) - 1}, but got {index}"
    elif stage in names:
        return names.index(stage)
    else:
        message = f"no stage {stage!r}{did_you_mean(stage, names)} (stages: {', '.join(names)})"
    raise SpecError([Problem(spec.name, 0, 0, "curriculum.stages", message)])


def apply_to_spec(spec: Spec, overrides: dict[str, Any], where: str) -> Spec:
    """``spec`` with dotted-path ``overrides`` applied, validated; problems are shown at
    ``where`` (e.g. ``curriculum.stages.1.overrides``)."""
    if not overrides:
        return spec
    from uavspec.spec.loader import apply_overrides

    data = spec.model_dump(mode="json", exclude_none=True)
    try:
        data = apply_overrides(data, overrides, origin=where)
        return Spec.model_validate(data)
    except SpecError as error:
        raise SpecError([Problem(spec.name, 0, 0, where, str(p)) for p in error.problems]) from None
    except ValidationError as error:
        problems = [
            Problem(spec.name, 0, 0, where, f"{'.'.join(map(str, e['loc']))}: {e['msg']}")
            for e in error.errors(include_url=False)
        ]
        raise SpecError(problems) from None


def spec_for_stage(spec: Spec, stage: str | int | None) -> Spec:
    """``spec`` itself for ``stage=None``; else the stage's resolved spec."""
    if stage is None:
        return spec
    index = stage_index(spec, stage)
    overrides = stage_list(spec)[index].overrides
    return apply_to_spec(spec, overrides, f"curriculum.stages.{index}.overrides")
