"""``uavspec schema [--out FILE]``: the JSON Schema of spec files, for editors.

With the YAML language server (VS Code's YAML extension and others), put this first line in
a spec file to get completion, hover docs and errors as you type::

    # yaml-language-server: $schema=./uavspec.schema.json

(the path is relative to the spec file; an absolute path or URL works too).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from uavspec import __version__

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

_EPILOG = """\
Write it next to your specs and point each spec at it with a first line such as
  # yaml-language-server: $schema=./uavspec.schema.json
(the YAML language server, e.g. VS Code's YAML extension, then completes and checks keys)."""


def spec_schema() -> dict[str, Any]:
    """``Spec.model_json_schema()`` with ``$schema``, ``title`` and the loader's own keys.

    ``extends`` and ``overrides`` are read by the loader, not the model; they are added so an
    editor does not flag them.
    """
    from uavspec.spec.models import Spec

    schema = Spec.model_json_schema()
    properties = dict(schema.get("properties", {}))
    properties["extends"] = {
        "description": "Base spec file(s), relative to this file, deep-merged under this one "
        "in order (mappings merge, lists and scalars are replaced).",
        "anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
    }
    properties["overrides"] = {
        "description": "Dotted path -> value, applied after extends, e.g. "
        "'scenario.obstacles.count: 8' or 'rewards.terms.time_penalty.weight: 0.1'.",
        "type": "object",
    }
    head = {
        "$schema": SCHEMA_DIALECT,
        "title": f"uavspec experiment spec (uavspec {__version__})",
    }
    body = {k: v for k, v in schema.items() if k not in ("$schema", "title", "properties")}
    return {**head, **body, "properties": properties}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "schema",
        help="print the JSON Schema of spec files (for editor completion)",
        description="Print the JSON Schema of spec files: the spec model's schema plus the "
        "loader's own keys (extends, overrides).",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--out", default=None, metavar="FILE", help="write to FILE instead of stdout")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    text = json.dumps(spec_schema(), indent=2) + "\n"
    if args.out is None:
        print(text, end="")
        return 0
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    print(f"wrote {out}")
    return 0
