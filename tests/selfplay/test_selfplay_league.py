"""The fleet league: every ordered pairing played on the same games, rated by Elo."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fleet_studies import tiny_study

from uavspec.cli import main
from uavspec.errors import UavspecError
from uavspec.selfplay.league import play_fleet_league, run_fleet_league
from uavspec.selfplay.loop import SelfPlayRun

ENTRANTS = ["script:air_to_air_cooperative", "script:joint_air_defence", "script:idle"]


def test_pairings_cover_every_ordered_pair_with_consistent_counts() -> None:
    pairings = play_fleet_league(tiny_study(), ENTRANTS, games=4, seed=0)
    assert [(p.first, p.second) for p in pairings] == [
        (0, 1),
        (0, 2),
        (1, 0),
        (1, 2),
        (2, 0),
        (2, 1),
    ]
    for p in pairings:
        assert p.wins + p.draws + p.losses == 4
        assert p.outcomes == {"red": p.wins, "blue": p.losses, "draw": p.draws}
    # idle never fires: it wins no game as either side
    assert all(p.wins == 0 for p in pairings if p.first == 2)
    assert all(p.losses == 0 for p in pairings if p.second == 2)


def test_the_same_seed_plays_the_same_league() -> None:
    a = play_fleet_league(tiny_study(), ENTRANTS[:2], games=4, seed=1)
    b = play_fleet_league(tiny_study(), ENTRANTS[:2], games=4, seed=1)
    assert a == b


def test_a_checkpoint_plays_and_the_cli_writes_the_league(tmp_path: Path) -> None:
    study = tiny_study(
        pretrain=None, self_play={"initial": ["scratch"], "pool": {"pb": 1, "db": 1}}
    )
    run = SelfPlayRun(
        study.model_copy(update={"ppo": study.ppo.model_copy(update={"rounds": 1})}),
        tmp_path / "run",
    )
    run.run()
    record = run_fleet_league(
        study,
        [str(tmp_path / "run" / "final.pt"), *ENTRANTS[:2]],
        games=2,
        seed=0,
        prior_draws=1.0,
        resamples=50,
    )
    assert record["elo"] is not None and len(record["elo"]["ratings"]) == 3
    spec = tmp_path / "study.yaml"
    spec.write_text(
        "name: tiny\ngame: {decision_interval: 60, time_limit: 600}\nself_play: {initial: [scratch]}\n"
    )
    code = main(
        [
            "league",
            str(spec),
            *ENTRANTS,
            "--games",
            "2",
            "--prior-draws",
            "1",
            "--resamples",
            "50",
            "--out",
            str(tmp_path / "league"),
        ]
    )
    assert code == 0
    saved = json.loads((tmp_path / "league" / "league.json").read_text())
    assert saved["entrants"] == ENTRANTS and (tmp_path / "league" / "league.png").is_file()


def test_an_unknown_entrant_is_refused_before_any_game() -> None:
    with pytest.raises(UavspecError, match="neither script:NAME nor"):
        play_fleet_league(tiny_study(), ["script:idle", "no/such/file.pt"], games=2, seed=0)
    with pytest.raises(UavspecError, match="unknown fleet script"):
        play_fleet_league(tiny_study(), ["script:idle", "script:idel"], games=2, seed=0)
