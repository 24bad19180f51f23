"""`uavspec run` of a game: roles trained per stage, carried per role, the final games, resume."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from tests.study.study_helpers import HERE, deterministic, differences, read_results
from uavspec.study import run_study

GAME = HERE / "specs" / "tiny_game.yaml"


@pytest.fixture(scope="module")
def twice(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    runs = []
    for name in ("a", "b"):
        out = tmp_path_factory.mktemp(name)
        run_study(GAME, out=out, progress=False, render=name == "a")
        runs.append(out)
    return runs[0], runs[1]


def test_a_game_study_is_reproducible(twice: tuple[Path, Path]) -> None:
    a, b = (deterministic(read_results(d), drop=("run_dir", "started", "finished")) for d in twice)
    assert differences(a, b) == []


def test_each_algorithm_plays_its_final_games_with_every_teams_wins(
    twice: tuple[Path, Path],
) -> None:
    results = read_results(twice[0])
    for label in ("ppo_vs_sac", "ppo_vs_script"):
        evaluation = results["algorithms"][label]["evaluation"]
        assert evaluation["episodes"] == 16
        wins = evaluation["wins"]
        assert set(wins) == {"pursuers", "evaders"}
        total = sum(w["count"] for w in wins.values()) + evaluation["ties"]["count"]
        assert total <= 16 and sum(evaluation["outcomes"].values()) == 16
        assert evaluation["primary_team"] == "pursuers"
        assert evaluation["successes"] == wins["pursuers"]["count"]
    report = (twice[0] / "report" / "report.md").read_text()
    assert "## Games" in report and "plots/games_s1_near.png" in report
    assert "plots/curves_s1_near.png" not in report  # no one-agent algorithm ran
    assert (twice[0] / "report" / "plots" / "games_s2_full.png").is_file()
    assert (twice[0] / "report" / "plots" / "scenarios" / "stage_near.png").is_file()


def test_the_next_stage_starts_from_the_selected_roles(twice: tuple[Path, Path]) -> None:
    results = read_results(twice[0])
    stages = results["algorithms"]["ppo_vs_sac"]["stages"]
    near, full = stages[0], stages[1]
    selected = near["trials"][near["selected_slot"]]
    carried = full["trials"][0]["init_from"]
    assert carried == selected["checkpoint"]
    payload = torch.load(twice[0] / carried, weights_only=False)
    assert set(payload["roles"]) == {"pursuer", "evader"}
    assert payload["agents"]["evader"] == ["evader"]


def test_the_search_sets_a_roles_hyperparameter(twice: tuple[Path, Path]) -> None:
    trials = read_results(twice[0])["algorithms"]["ppo_vs_sac"]["stages"][0]["trials"]
    rates = [t["params"]["roles.pursuer.algorithm.learning_rate"] for t in trials]
    resolved = [
        t["hyperparameters"]["roles"]["pursuer"]["algorithm"]["learning_rate"] for t in trials
    ]
    assert rates == resolved and rates[0] != rates[1]


def test_a_finished_game_study_recomputes_nothing(twice: tuple[Path, Path]) -> None:
    before = read_results(twice[1])
    run_study(GAME, out=twice[1], progress=False, render=False)
    after = read_results(twice[1])
    drop = ("run_dir", "started", "finished")
    assert differences(deterministic(before, drop), deterministic(after, drop)) == []
