"""The committed attacker/defender evidence (reports/chen2024/) is what its drones do.

A committed checkpoint replays, in `uavspec evaluate`, the committed final test of its run
(sampled actions, the run's seed and batches); it plays fresh seeds and a start not in the
repo; and the README renders again, byte for byte, from the committed files alone.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from uavspec.cli import main

REPORT = Path("reports/chen2024")
SPECS = Path("specs/chen2024")
KEYS = ("episodes", "wins", "ties", "outcomes", "returns_by_role", "mean_length")


def _test_of(name: str, scenario: str) -> dict:
    results = json.loads((REPORT / "results" / f"{name}.json").read_text())
    algorithm = next(iter(results["algorithms"].values()))
    cell = algorithm["scenarios"].get(scenario)
    return cell["evaluation"] if cell and cell["evaluation"] else algorithm["evaluation"]


@pytest.mark.parametrize(
    ("name", "spec", "scenario", "seed"),
    [("redesigned-seed0", "redesigned.yaml", "changed_start", 0),
     ("original-seed1", "original.yaml", "evaluation", 1)],
)  # fmt: skip
def test_a_committed_checkpoint_replays_its_final_test(
    name: str, spec: str, scenario: str, seed: int, tmp_path: Path
) -> None:
    out = tmp_path / "evaluation.json"
    args = [str(REPORT / "checkpoints" / f"{name}.pt"), str(SPECS / spec), "--scenario", scenario]
    args += ["--stochastic", "--set", f"seed={seed}", "--json", str(out)]
    assert main(["evaluate", *args]) == 0
    mine, theirs = json.loads(out.read_text()), _test_of(name, scenario)
    assert {k: mine[k] for k in KEYS} == {k: theirs[k] for k in KEYS}


def test_a_committed_checkpoint_plays_fresh_seeds_and_a_start_not_in_the_repo(
    tmp_path: Path,
) -> None:
    out = tmp_path / "evaluation.json"
    moved = "scenario.agents.attacker.spawn.position=[25, 5, 12]"
    args = [str(REPORT / "checkpoints" / "redesigned-seed1.pt"), str(SPECS / "redesigned.yaml")]
    args += ["--stochastic", "--episodes", "50", "--seed", "987", "--set", moved]
    assert main(["evaluate", *args, "--json", str(out)]) == 0
    record = json.loads(out.read_text())
    wins = sum(w["count"] for w in record["wins"].values()) + record["ties"]["count"]
    assert record["episodes"] == 50 and wins == sum(record["outcomes"].values()) == 50


def test_the_readme_renders_again_from_the_committed_files(tmp_path: Path) -> None:
    copy = tmp_path / "chen2024"
    shutil.copytree(REPORT, copy, ignore=shutil.ignore_patterns("plots", "README.md"))
    script = Path("runners/chen2024_report.py")
    subprocess.run([sys.executable, str(script), "--out", str(copy)], check=True)
    assert (copy / "README.md").read_text() == (REPORT / "README.md").read_text()
    assert (copy / "summary.json").read_text() == (REPORT / "summary.json").read_text()
    assert sorted(p.name for p in (copy / "plots").iterdir()) == sorted(
        p.name for p in (REPORT / "plots").iterdir()
    )
