"""Studies: curriculum stages, Optuna search, carry-over, resume, workers, final evaluation.

>>> from uavspec.study import run_study
>>> run_dir, results = run_study("specs/quickstart.yaml")      # -> runs/quickstart/results.json

Attributes are imported on first use (Optuna and the trainers load only when a study runs).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "run_study": "uavspec.study.runner",
    "run_worker": "uavspec.study.runner",
    "load_plan": "uavspec.study.runner",
    "build_plan": "uavspec.study.plan",
    "Plan": "uavspec.study.plan",
    "StudyFailed": "uavspec.study.trial",
    "evaluate": "uavspec.study.evaluate",
    "Evaluation": "uavspec.study.evaluate",
    "wilson_interval": "uavspec.study.evaluate",
}

if TYPE_CHECKING:
    from uavspec.study.evaluate import Evaluation, evaluate, wilson_interval
    from uavspec.study.plan import Plan, build_plan
    from uavspec.study.runner import load_plan, run_study, run_worker
    from uavspec.study.trial import StudyFailed

__all__ = [
    "Evaluation",
    "Plan",
    "StudyFailed",
    "build_plan",
    "evaluate",
    "load_plan",
    "run_study",
    "run_worker",
    "wilson_interval",
]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'uavspec.study' has no attribute {name!r}")
