"""Resolve a curriculum stage: the base spec with the stage's dotted-path overrides applied.

``curriculum.stages`` is a list of mappings with a ``name`` and ``overrides`` (dotted path ->
value, the same syntax as a spec's top-level ``overrides``). The study runner validates stages
strictly; here a stage is applied and the result re-validated.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from uavspec.errors import Problem, SpecError, did_you_mean
from uavspec.spec.models import Spec


def stage_entries(spec: Spec) -> list[dict[str, Any]]:
    """The raw stage mappings of ``spec`` (empty without a curriculum)."""
    if spec.curriculum is None:
        return []
    stages = (spec.curriculum.model_extra or {}).get("stages", [])
    return [dict(s) for s in stages]


def spec_for_stage(spec: Spec, stage: str | int | None) -> Spec:
    """``spec`` itself for ``stage=None``; else the stage's resolved spec."""
    if stage is None:
        return spec
    entries = stage_entries(spec)
    names = [str(e.get("name", i)) for i, e in enumerate(entries)]
    if isinstance(stage, int) or (isinstance(stage, str) and stage.isdigit()):
        index = int(stage)
        if not 0 <= index < len(entries):
            raise SpecError(
                [Problem(spec.name, 0, 0, "curriculum.stages", f"no stage {index}: {names}")]
            )
    elif stage in names:
        index = names.index(stage)
    else:
        raise SpecError(
            [
                Problem(
                    spec.name,
                    0,
                    0,
                    "curriculum.stages",
                    f"no stage {stage!r}{did_you_mean(stage, names)} (stages: {names})",
                )
            ]
        )
    from uavspec.spec.loader import apply_overrides

    data = spec.model_dump(mode="json", exclude_none=True)
    overrides = entries[index].get("overrides") or {}
    data = apply_overrides(data, overrides)
    try:
        return Spec.model_validate(data)
    except ValidationError as error:
        where = f"curriculum.stages.{index}.overrides"
        raise SpecError(
            [
                Problem(spec.name, 0, 0, where, f"{'.'.join(map(str, e['loc']))}: {e['msg']}")
                for e in error.errors()
            ]
        ) from None
