"""Options shared by several commands: ``--set PATH=VALUE`` spec overrides."""

from __future__ import annotations

import argparse
from typing import Any

from uavspec.errors import Problem, SpecError


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    """``--set PATH=VALUE`` (repeatable), collected in ``args.overrides``."""
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        help="override one spec value by dotted path (repeatable; applied in order)",
    )


def parse_overrides(assignments: list[str]) -> dict[str, Any]:
    """``["a.b=1", "c=[x, y]"]`` -> ``{"a.b": 1, "c": ["x", "y"]}`` (values parsed as YAML);
    every bad assignment is reported, the n-th at ``--set:n:0``."""
    from uavspec.spec.loader import parse_assignment

    overrides: dict[str, Any] = {}
    problems: list[Problem] = []
    for index, text in enumerate(assignments, start=1):
        try:
            key, value = parse_assignment(text, origin="--set", index=index)
        except SpecError as error:
            problems += error.problems
        else:
            overrides[key] = value
    if problems:
        raise SpecError(problems)
    return overrides
