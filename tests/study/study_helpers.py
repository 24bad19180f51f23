"""Shared helpers of the study runner tests: the tiny spec, results without timing fields."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
TINY = HERE / "specs" / "tiny.yaml"
TIMING_KEYS = ("timing", "perf")


def deterministic(value: Any, drop: tuple[str, ...] = ()) -> Any:
    """``value`` without timing fields (``*_s``, ``*_percent``, under ``timing``/``perf``) and
    without the keys in ``drop``."""
    if isinstance(value, dict):
        return {
            k: deterministic(v, drop)
            for k, v in value.items()
            if k not in TIMING_KEYS and not k.endswith(("_s", "_percent")) and k not in drop
        }
    if isinstance(value, list):
        return [deterministic(v, drop) for v in value]
    return value


def differences(a: Any, b: Any, path: str = "") -> list[str]:
    """The paths where two JSON-like values differ, with both values (empty: equal)."""
    if type(a) is not type(b):
        return [f"{path}: {a!r} != {b!r}"]
    if isinstance(a, dict):
        return [d for k in sorted(set(a) | set(b), key=str)
                for d in differences(a.get(k), b.get(k), f"{path}.{k}")]  # fmt: skip
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} items != {len(b)}"]
        return [
            d
            for i, (x, y) in enumerate(zip(a, b, strict=True))
            for d in differences(x, y, f"{path}[{i}]")
        ]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]


def read_results(run_dir: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((run_dir / "results.json").read_text())
    return data


def cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "uavspec.cli", *args]


def cli_env() -> dict[str, str]:
    return {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def run_cli(*args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        cli(*args), capture_output=True, text=True, timeout=timeout, env=cli_env(), check=False
    )
