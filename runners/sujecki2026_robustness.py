"""Robustness of the committed quadrotor-study policies beyond the one unseen test layout.

Each committed checkpoint (reports/sujecki2026/checkpoints/) runs 100 deterministic attempts
in variants of ``specs/sujecki2026/test_unseen.yaml``: other fixed layouts, a new random
layout every attempt, denser and sparser forests, targets closer to the trunks, and the test
mirrored back to the training side. Nothing here was used for training or selection.

Usage: python runners/sujecki2026_robustness.py [--out reports/sujecki2026/robustness.md]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")

UNSEEN = "specs/sujecki2026/test_unseen.yaml"
CHECKPOINTS = Path("reports/sujecki2026/checkpoints")
SEED = 777  # not a seed of the study (2026, 2027, 1-3)

VARIANTS: list[tuple[str, dict[str, Any]]] = [
    ("the unseen test (layout 170)", {}),
    ("layout 171", {"scenario.obstacles.layout_seed": 171}),
    ("layout 172", {"scenario.obstacles.layout_seed": 172}),
    ("layout 173", {"scenario.obstacles.layout_seed": 173}),
    ("a new random layout every attempt", {"scenario.obstacles.layout_seed": None}),
    ("12 trees (layout 174)", {"scenario.obstacles.count": 12,
                               "scenario.obstacles.layout_seed": 174}),
    ("5 trees (layout 175)", {"scenario.obstacles.count": 5,
                              "scenario.obstacles.layout_seed": 175}),
    ("targets 1.5 m from trunks (random layouts)", {"scenario.obstacles.layout_seed": None,
                                                    "scenario.obstacles.keep_out": 1.5}),
    ("mirrored to the training side (x > 0, layout 176)", {
        "scenario.obstacles.layout_seed": 176,
        "scenario.obstacles.region_x": [4, 28],
        "scenario.target.spawn": {"kind": "uniform_box", "low": [20, -12, 3],
                                  "high": [30, 12, 9]},
        "scenario.agents.uav.spawn": {"kind": "uniform_box", "low": [-6, -4, 3],
                                      "high": [-2, 4, 7]},
    }),
]  # fmt: skip


def evaluate(checkpoint: Path, overrides: dict[str, Any]) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "evaluation.json"
        cmd = [sys.executable, "-m", "uavspec.cli", "evaluate", str(checkpoint), UNSEEN]
        cmd += ["--episodes", "100", "--seed", str(SEED), "--json", str(out)]
        for path, value in overrides.items():
            cmd += ["--set", f"{path}={json.dumps(value)}"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return dict(json.loads(out.read_text()))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="reports/sujecki2026/robustness.md")
    args = parser.parse_args()
    labels = sorted(p.stem for p in CHECKPOINTS.glob("*.pt"))
    lines = [
        "# Robustness of the committed policies",
        "",
        "100 deterministic attempts per cell with env seed "
        f"{SEED}, in variants of `{UNSEEN}` (`--set` overrides below); successes, and in "
        "brackets the Wilson 95 % interval. Written by `runners/sujecki2026_robustness.py`.",
        "",
        "| scenario | " + " | ".join(labels) + " | overrides |",
        "| --- | " + " | ".join("---:" for _ in labels) + " | --- |",
    ]
    for name, overrides in VARIANTS:
        cells = []
        for label in labels:
            ev = evaluate(CHECKPOINTS / f"{label}.pt", overrides)
            lo, hi = ev["success_interval"]
            cells.append(f"{ev['successes']} [{lo:.2f}, {hi:.2f}]")
        shown = ", ".join(f"`{k}={json.dumps(v)}`" for k, v in overrides.items()) or "–"
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {shown} |")
        print(lines[-1])
    Path(args.out).write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
