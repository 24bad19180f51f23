"""What the bit-identity checks share: the reference side streams its records over a pipe,
this side replays the same runs and compares every array of every record byte for byte."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

Runs = Iterable[tuple[str, Iterable[dict[str, Any]]]]
"""Named runs, each an iterable of records (name -> array)."""


def same(a: Any, b: Any) -> bool:
    """Equal arrays, and the same bytes of the same dtype and shape (-0.0 and nan included;
    object arrays by their items; ``bytes`` as they are)."""
    if isinstance(a, bytes) or isinstance(b, bytes):
        return a == b
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype == object:
        return a.tolist() == b.tolist()
    return a.tobytes() == b.tobytes() and bool(np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))


def emit(runs: Runs) -> None:
    """The reference side: a header naming its uavspec, then every record, to stdout."""
    import uavspec

    out = sys.stdout.buffer
    pickle.dump({"uavspec": uavspec.__file__}, out)
    for _, records in runs:
        for rec in records:
            pickle.dump(rec, out, protocol=pickle.HIGHEST_PROTOCOL)
    out.flush()


def compare(command: list[str], reference: str, runs: Runs) -> int:
    """Start ``command`` (this script with ``--emit``) in the ``reference`` checkout, replay
    ``runs`` here and compare record by record; 0 when every one is identical, else 1 after
    printing the first that differs."""
    import uavspec

    env = {**os.environ, "PYTHONPATH": str(Path(reference).resolve())}
    ref = subprocess.Popen(command, stdout=subprocess.PIPE, env=env, cwd=reference)
    assert ref.stdout is not None
    head = pickle.load(ref.stdout)
    print(f"reference: {head['uavspec']}\nthis:      {uavspec.__file__}", flush=True)
    for name, records in runs:
        started, count, arrays = time.perf_counter(), 0, 0
        for step, mine in enumerate(records):
            theirs = pickle.load(ref.stdout)
            differ = [k for k in theirs if k not in mine or not same(mine[k], theirs[k])]
            if differ or sorted(theirs) != sorted(mine):
                print(f"{name} record {step}: differs in {differ or 'its keys'}")
                ref.kill()
                return 1
            count, arrays = count + 1, arrays + len(theirs)
        wall = time.perf_counter() - started
        print(f"{name}: {count} records, {arrays} arrays identical ({wall:.1f} s)", flush=True)
    return ref.wait()


__all__ = ["Runs", "compare", "emit", "same"]
