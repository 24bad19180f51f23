"""The committed self-play evidence (reports/song2023/) is what its policies do.

A committed final policy replays its run's committed panel test game for game, and plays in a
league against opponents the study never met (panel variants of another seed); the README
renders again, byte for byte, from the committed files alone.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from uavspec.selfplay.evaluate import panel_names, play_test_games
from uavspec.selfplay.league import play_fleet_league
from uavspec.selfplay.policy_io import derived_seed, load_policy
from uavspec.selfplay.spec import load_fleet_study

REPORT = Path("reports/song2023")
SPEC = Path("specs/song2023/pbdb.yaml")


def test_a_committed_policy_replays_its_panel_test() -> None:
    study = load_fleet_study(SPEC, {"seed": 0})
    net = load_policy(REPORT / "checkpoints" / "pbdb-seed0.pt")[0]
    committed = json.loads((REPORT / "results" / "pbdb-seed0.json").read_text())[
        "test_games_per_game"
    ]
    games = play_test_games(
        study, net, panel_names(study), len(committed["opponents"]), derived_seed(0, 41)
    )
    assert games.opponents == committed["opponents"]
    for field, values in games.per_game().items():
        np.testing.assert_array_equal(values, committed[field], err_msg=field)


def test_a_committed_policy_plays_opponents_not_in_the_study() -> None:
    study = load_fleet_study(SPEC, {"seed": 0, "evaluation.panel_seed": 77})  # another panel
    policy = str(REPORT / "checkpoints" / "pbdb-seed0.pt")
    pairings = play_fleet_league(
        study, [policy, "script:rule_003", "script:random"], games=6, seed=5
    )
    assert len(pairings) == 6
    assert all(p.wins + p.draws + p.losses == 6 for p in pairings)


def test_the_readme_renders_again_from_the_committed_files(tmp_path: Path) -> None:
    copy = tmp_path / "song2023"
    shutil.copytree(
        REPORT, copy, ignore=shutil.ignore_patterns("plots", "README.md", "summary.json")
    )
    script = Path("runners/song2023_report.py")
    subprocess.run([sys.executable, str(script), "--out", str(copy)], check=True)
    assert (copy / "README.md").read_text() == (REPORT / "README.md").read_text()
    assert (copy / "summary.json").read_text() == (REPORT / "summary.json").read_text()
    assert sorted(p.name for p in (copy / "plots").iterdir()) == sorted(
        p.name for p in (REPORT / "plots").iterdir()
    )
