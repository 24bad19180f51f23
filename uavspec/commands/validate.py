"""``uavspec validate SPEC [--set PATH=VALUE ...]``: check a spec without running anything.

A valid spec prints a one-screen summary and exits 0. An invalid one prints every problem,
one per line (``file:line:column: key.path: message``), to stderr and exits 2.
"""

from __future__ import annotations

import argparse
from typing import Any

from uavspec.errors import Problem, SpecError

_EPILOG = """\
--set values are YAML: --set termination.max_steps=200 --set actions.locked=[vz]
--set rewards.terms.time_penalty.weight=0.1 (a list entry is picked by index, name or kind).
A problem with the n-th --set is shown as --set:n:0."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "validate",
        help="check a spec file and print a summary",
        description="Check a spec (YAML syntax, extends, overrides, every field, cross-field "
        "rules) without running anything. Valid: a summary, exit 0. Invalid: one line per "
        "problem on stderr (file:line:column: key.path: message), exit 2.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", help="spec YAML file")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        help="override one value by dotted path (repeatable; applied in order)",
    )
    p.add_argument(
        "--layout",
        action="store_true",
        help="also print every observation component with its index range",
    )
    p.set_defaults(func=run)


def parse_overrides(assignments: list[str]) -> dict[str, Any]:
    """``["a.b=1", "c=[x, y]"]`` -> ``{"a.b": 1, "c": ["x", "y"]}`` (values parsed as YAML)."""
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


def run(args: argparse.Namespace) -> int:
    from uavspec.spec.loader import load_spec_with_source

    overrides = parse_overrides(args.overrides)
    spec, source = load_spec_with_source(args.spec, overrides, overrides_origin="--set")
    from uavspec.envs.summary import describe_spec

    print(describe_spec(spec, layout=args.layout))
    if len(source.files) > 1:
        print(f"extends: {' <- '.join(reversed(source.files))}")
    print(f"{source.file}: ok")
    return 0
