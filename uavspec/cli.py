"""The ``uavspec`` command. Each subcommand is a module in :mod:`uavspec.commands`.

Exit codes: 0 success, 1 a run failed, 2 bad input (spec, path or arguments), 130 interrupted.
"""

from __future__ import annotations

import argparse
import sys

from uavspec import __version__
from uavspec.commands import COMMANDS
from uavspec.errors import SpecError, UavspecError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="uavspec", description="Declarative, reproducible RL studies of UAV behaviour."
    )
    parser.add_argument("--version", action="version", version=f"uavspec {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except SpecError as error:
        for problem in error.problems:
            print(problem, file=sys.stderr)
        return 2
    except UavspecError as error:
        print(f"uavspec: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("uavspec: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
