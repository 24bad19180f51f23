"""Reports of a run directory: tables (Markdown, LaTeX, CSV), plots (PNG) and golden files.

>>> from uavspec.report import render_report
>>> render_report(Path("runs/quickstart"))          # -> runs/quickstart/report/report.md

Attributes are imported on first use, so importing the package does not load matplotlib.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "render_report": "uavspec.report.render",
    "load_results": "uavspec.report.results",
    "make_golden": "uavspec.report.golden",
    "write_golden": "uavspec.report.golden",
    "load_golden": "uavspec.report.golden",
    "compare": "uavspec.report.golden",
    "verify_run": "uavspec.report.golden",
    "Difference": "uavspec.report.golden",
    "Table": "uavspec.report.table",
}

if TYPE_CHECKING:
    from uavspec.report.golden import (
        Difference,
        compare,
        load_golden,
        make_golden,
        verify_run,
        write_golden,
    )
    from uavspec.report.render import render_report
    from uavspec.report.results import load_results
    from uavspec.report.table import Table

__all__ = [
    "Difference",
    "Table",
    "compare",
    "load_golden",
    "load_results",
    "make_golden",
    "render_report",
    "verify_run",
    "write_golden",
]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'uavspec.report' has no attribute {name!r}")
