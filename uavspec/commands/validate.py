"""``uavspec validate SPEC [--set PATH=VALUE ...]``: check a spec without running anything.

A valid spec prints a summary and exits 0: the world in words (extent, obstacles, start and
target regions, wind, sensor noise), what the policy sees, does and is paid for, and what each
curriculum stage and each evaluation scenario changes (``obstacles.count: 1-3 -> 9``). An invalid one prints every problem,
one per line (``file:line:column: key.path: message``), to stderr and exits 2. Warnings (a
stage whose sampler or pruner cannot act within its trials) go to stderr in the same form
and leave the exit code 0.
"""

from __future__ import annotations

import argparse
import sys

from uavspec.commands._options import add_set_argument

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
    add_set_argument(p)
    p.add_argument(
        "--layout",
        action="store_true",
        help="also print every observation component with its index range",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from uavspec.commands._options import parse_overrides
    from uavspec.spec.loader import load_spec_with_source

    overrides = parse_overrides(args.overrides)
    from uavspec.commands._fleet import is_fleet_game, is_fleet_spec

    if is_fleet_spec(args.spec) or is_fleet_game(args.spec):
        from uavspec.selfplay import summary

        if is_fleet_game(args.spec):
            from uavspec.fleet.loader import load_fleet_game

            print("\n".join(summary.describe_game(load_fleet_game(args.spec))))
        else:
            from uavspec.selfplay.spec import load_fleet_study

            print(summary.describe_study(load_fleet_study(args.spec, overrides)))
        print(f"{args.spec}: ok")
        return 0
    spec, source = load_spec_with_source(args.spec, overrides, overrides_origin="--set")
    from uavspec.envs.summary import describe_spec

    print(describe_spec(spec, layout=args.layout))
    from uavspec.study.plan import build_plan
    from uavspec.study.scenario_cells import describe_cells, evaluation_bases, study_cells

    base, bases = evaluation_bases(spec, source)
    cells = study_cells(build_plan(spec, evaluation_base=base, scenario_bases=bases), overrides)
    print("stages and evaluation scenarios (--set applied last, as evaluate and render do):")
    print("\n".join(f"  {line}" for line in describe_cells(cells)))
    if len(source.files) > 1:
        print(f"extends: {' <- '.join(reversed(source.files))}")
    from uavspec.spec._study_warnings import study_warnings

    for warning in study_warnings(spec, source.sources):
        print(warning, file=sys.stderr)
    print(f"{source.file}: ok")
    return 0
