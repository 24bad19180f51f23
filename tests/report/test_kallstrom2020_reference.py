"""The committed reconnaissance evidence (reports/kallstrom2020/) is what its aircraft do.

A committed checkpoint replays, in `uavspec evaluate`, the committed final test of its run at
one radius (the run's seed and batches, deterministic actions) and plays a radius not in the
study; the README renders again, byte for byte, from the committed files alone.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from uavspec.cli import main

REPORT = Path("reports/kallstrom2020")
SPECS = Path("specs/kallstrom2020")
KEYS = ("episodes", "wins", "ties", "outcomes", "returns_by_role", "returns_by_team")


def _test_of(name: str, scenario: str) -> dict:
    results = json.loads((REPORT / "results" / f"{name}.json").read_text())
    return results["algorithms"]["maddpg"]["scenarios"][scenario]["evaluation"]


@pytest.mark.parametrize(("variant", "seed"), [("cur1", 1), ("fix5", 0)])
def test_a_committed_checkpoint_replays_its_final_test(
    variant: str, seed: int, tmp_path: Path
) -> None:
    name = f"{variant}-seed{seed}"
    out = tmp_path / "evaluation.json"
    args = [str(REPORT / "checkpoints" / f"{name}.pt"), str(SPECS / f"recon_{variant}.yaml")]
    args += ["--scenario", "r5km", "--set", f"seed={seed}", "--json", str(out)]
    assert main(["evaluate", *args]) == 0
    mine, theirs = json.loads(out.read_text()), _test_of(name, "r5km")
    assert {k: mine[k] for k in KEYS} == {k: theirs[k] for k in KEYS}


def test_a_committed_checkpoint_plays_a_radius_not_in_the_study(tmp_path: Path) -> None:
    out = tmp_path / "evaluation.json"
    args = [str(REPORT / "checkpoints" / "cur1-seed0.pt"), str(SPECS / "recon_cur1.yaml")]
    args += ["--episodes", "40", "--seed", "321", "--set", "scenario.parameters.R=7500.0"]
    assert main(["evaluate", *args, "--json", str(out)]) == 0
    record = json.loads(out.read_text())
    assert record["episodes"] == 40 == sum(record["outcomes"].values())
    assert len(record["returns_by_team"]["blue"]["games"]) == 40


def test_the_readme_renders_again_from_the_committed_files(tmp_path: Path) -> None:
    copy = tmp_path / "kallstrom2020"
    shutil.copytree(REPORT, copy, ignore=shutil.ignore_patterns("plots", "README.md", "airstrike"))
    script = Path("runners/kallstrom2020_report.py")
    subprocess.run([sys.executable, str(script), "--out", str(copy)], check=True)
    assert (copy / "README.md").read_text() == (REPORT / "README.md").read_text()
    assert (copy / "summary.json").read_text() == (REPORT / "summary.json").read_text()
    assert sorted(p.name for p in (copy / "plots").iterdir()) == sorted(
        p.name for p in (REPORT / "plots").iterdir()
    )


def test_the_airstrike_readme_renders_again_from_the_committed_files(tmp_path: Path) -> None:
    copy = tmp_path / "airstrike"
    shutil.copytree(REPORT / "airstrike", copy, ignore=shutil.ignore_patterns("plots", "README.md"))
    script = Path("runners/kallstrom2020_report.py")
    subprocess.run([sys.executable, str(script), "--airstrike", "--out", str(copy)], check=True)
    assert (copy / "README.md").read_text() == (REPORT / "airstrike" / "README.md").read_text()
    assert (copy / "summary.json").read_text() == (
        REPORT / "airstrike" / "summary.json"
    ).read_text()


def test_a_committed_airstrike_checkpoint_replays_its_final_test(tmp_path: Path) -> None:
    out = tmp_path / "evaluation.json"
    args = [str(REPORT / "airstrike" / "checkpoints" / "maddpg-seed1.pt")]
    args += [str(SPECS / "airstrike.yaml"), "--scenario", "theta08", "--set", "seed=1"]
    assert main(["evaluate", *args, "--json", str(out)]) == 0
    results = json.loads((REPORT / "airstrike" / "results" / "seed1.json").read_text())
    theirs = results["algorithms"]["maddpg"]["scenarios"]["theta08"]["evaluation"]
    mine = json.loads(out.read_text())
    keys = ("episodes", "outcomes", "returns_by_team", "objectives_by_agent")
    assert {k: mine[k] for k in keys} == {k: theirs[k] for k in keys}
