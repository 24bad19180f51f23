"""What the study runners share: one seeded ``uavspec run`` of a spec in its own folder, the
one trial folder of a finished run, and the seeds whose results a report folder holds."""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_spec(spec: Path, seed: int, out: Path, *, quick: bool = False) -> tuple[float, int]:
    """``uavspec run SPEC --set seed=S`` into ``out`` (resumed if it exists; ``quick``: the
    smoke-run budget), its output in ``out.parent/seed-S.log``; (wall s, exit code)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    command = [
        sys.executable, "-m", "uavspec", "run", str(spec), "--set", f"seed={seed}",
        "--out", str(out), "--no-report", "--no-progress", "--quiet",
    ]  # fmt: skip
    if quick:
        command.append("--quick")
    start = time.perf_counter()
    with (out.parent / f"seed-{seed}.log").open("w", encoding="utf-8") as log:
        code = subprocess.call(command, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
    return time.perf_counter() - start, code


def one_slot(run: Path, stage: str, algorithm: str) -> Path:
    """The run's one trial folder of ``algorithm`` in ``stage`` (a stage of one trial)."""
    slots = sorted((run / "tb" / stage / algorithm).glob("slot-*"))
    if len(slots) != 1:
        raise SystemExit(f"{run}: expected one trial of {algorithm}, found {slots}")
    return slots[0]


def seeds_in(results: Path, prefix: str = "") -> list[int]:
    """The seeds S of the files ``PREFIXseedS.json`` in ``results``, in order."""
    found = []
    for path in results.glob(f"{prefix}seed*.json"):
        match = re.fullmatch(rf"{re.escape(prefix)}seed(\d+)\.json", path.name)
        if match:
            found.append(int(match.group(1)))
    return sorted(found)
