"""``uavspec league``: entrants on each side, the round robin's known answers, its record,
plot and errors, and game checkpoints playing the side trained for."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from uavspec.cli import main
from uavspec.errors import UavspecError
from uavspec.spec.loader import load_spec
from uavspec.study.entrants import Side, entrant_source, game_sides
from uavspec.study.league import Pairing, play_pairing, result_matrices, run_league

ROOT = Path(__file__).resolve().parents[2]
PURSUIT = ROOT / "specs" / "pursuit_1v1.yaml"
CHEN = ROOT / "specs" / "chen2024" / "original.yaml"
CHECKPOINTS = ROOT / "reports" / "chen2024" / "checkpoints"
SCRIPTS = ["script:pursue", "script:evade", "script:hold"]


def test_sides_are_the_two_teams_and_a_script_aims_at_the_other_side() -> None:
    sides = game_sides(load_spec(PURSUIT))
    assert sides == (Side("pursuers", ("pursuer",)), Side("evaders", ("evader",)))
    assert entrant_source("script:pursue", sides[1])["other"] == "evader"
    assert entrant_source("script:evade,other=x", sides[0])["other"] == "x"  # given: kept
    assert "other" not in entrant_source("script:hold", sides[0])
    with pytest.raises(UavspecError, match=r"two sides .* has 1"):
        game_sides(load_spec(ROOT / "specs" / "quickstart.yaml"))


def test_matrices_count_each_pairing_from_both_views() -> None:
    pairings = [Pairing(0, 1, 3, 1, 0, {}), Pairing(1, 0, 2, 0, 2, {}), Pairing(0, 2, 0, 4, 0, {})]
    m = result_matrices(pairings, 3)
    # 0 against 1: 3 wins as first + 2 as second (the losses of 1 against 0); 1: 0 + 2
    np.testing.assert_array_equal(m["wins"], [[0, 5, 0], [2, 0, 0], [0, 0, 0]])
    np.testing.assert_array_equal(m["losses"], m["wins"].T)
    np.testing.assert_array_equal(m["draws"], [[0, 1, 4], [1, 0, 0], [4, 0, 0]])


def test_script_league_end_to_end(tmp_path: Path) -> None:
    """10 s games: the pursuer side's `pursue` (6 m/s) reaches a `hold`ing evader (at most 43 m
    away); a `hold`ing pursuer catches a `pursue`r flying at it and never an `evade`r."""
    out = tmp_path / "league"
    args = ["league", str(PURSUIT), *SCRIPTS, "--games", "4", "--resamples", "200"]
    args += ["--set", "termination.max_steps=100", "--out", str(out)]
    assert main(args) == 0
    record = json.loads((out / "league.json").read_text())
    assert (out / "league.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pairings = {(p["first"], p["second"]): p for p in record["pairings"]}
    assert len(pairings) == 6 and all(
        p["wins"] + p["draws"] + p["losses"] == 4 for p in pairings.values()
    )
    assert pairings["script:pursue", "script:hold"]["outcomes"] == {"capture": 4}
    assert pairings["script:hold", "script:pursue"]["wins"] == 4
    assert pairings["script:hold", "script:evade"]["losses"] == 4
    wins, losses = np.array(record["matrix"]["wins"]), np.array(record["matrix"]["losses"])
    np.testing.assert_array_equal(wins, losses.T)
    ratings = record["elo"]["ratings"]
    assert sum(ratings.values()) / 3 == pytest.approx(1500.0)
    for name, (low, high) in record["elo"]["intervals"].items():
        assert low <= ratings[name] + 1e-9 and ratings[name] <= high + 1e-9
    assert ratings["script:pursue"] > ratings["script:evade"]


def test_a_league_is_reproducible() -> None:
    """Seeded games (every pairing the same starts) and a seeded bootstrap."""
    spec = load_spec(PURSUIT, {"termination.max_steps": 30})

    def league() -> dict[str, object]:
        return run_league(spec, SCRIPTS[:2], games=3, seed=4, resamples=100, prior_draws=1.0)

    first = league()
    assert league() == first
    assert first["seed"] == 4 and first["elo"]["bootstrap_seed"] == 0  # type: ignore[index]


def test_a_game_checkpoint_plays_each_side_with_the_role_trained_for_it() -> None:
    spec = load_spec(CHEN)
    sides = game_sides(spec)
    original, redesigned = (
        str(CHECKPOINTS / "original-seed0.pt"),
        str(CHECKPOINTS / "redesigned-seed0.pt"),
    )
    whole = play_pairing(spec, sides, original, redesigned, games=1, seed=0, num_envs=1)
    roles = play_pairing(
        spec, sides, f"{original}#defender", f"{redesigned}#attacker", games=1, seed=0, num_envs=1
    )
    keep = ("wins", "ties", "outcomes", "returns_by_team", "mean_length")
    assert {k: whole[k] for k in keep} == {k: roles[k] for k in keep}


def test_checkpoint_league_runs_and_rates(tmp_path: Path) -> None:
    out = tmp_path / "chen.json"
    args = ["league", str(CHEN), str(CHECKPOINTS / "original-seed0.pt"), "script:hold"]
    args += ["--games", "1", "--resamples", "50", "--prior-draws", "1", "--json", str(out)]
    args += ["--anchor", "script:hold"]
    assert main(args) == 0
    record = json.loads(out.read_text())
    assert record["elo"]["ratings"]["script:hold"] == 1500.0
    assert record["elo"]["anchor"] == "script:hold" and len(record["pairings"]) == 2


@pytest.mark.parametrize(
    ("entrant", "message"),
    [
        ("script:evad", "entrant 'script:evad': policy.script: unknown script 'evad'; did you mean 'evade'?"),
        ("script:hold,speed=2", "entrant 'script:hold,speed=2': policy.speed: unknown key 'speed'"),
        ("missing.pt", "entrant 'missing.pt': checkpoint 'missing.pt' does not exist"),
        (
            str(CHECKPOINTS / "original-seed0.pt"),
            "no member of the checkpoint's game played agents ['pursuer'] of side 'pursuers'",
        ),
    ],
)  # fmt: skip
def test_a_bad_entrant_is_one_line_naming_it_with_exit_code_2(
    entrant: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["league", str(PURSUIT), "script:pursue", entrant, "--games", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and entrant in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["script:pursue"], "at least 2 entrants"),
        (["script:pursue", "script:pursue"], "entrants must differ"),
        (["script:pursue", "script:hold", "--anchor", "script:evade"], "--anchor must be one"),
        (["script:pursue", "script:hold", "--games", "0"], "--games must be >= 1"),
    ],
)
def test_bad_league_options_exit_2(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["league", str(PURSUIT), *args]) == 2
    assert message in capsys.readouterr().err


def test_a_disconnected_league_keeps_its_games_and_says_why(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`evade` never scores against `pursue`: caught as the evader, and as the pursuer it
    flies away from a `pursue`r that cannot catch it (4.5 m/s against 6)."""
    out = tmp_path / "league"
    args = ["league", str(PURSUIT), "script:pursue", "script:evade", "--games", "2"]
    assert main([*args, "--set", "termination.max_steps=100", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "script:evade never scored (won or drew) against script:pursue" in err
    assert "--prior-draws" in err and err.count("\n") == 1
    record = json.loads((out / "league.json").read_text())
    assert record["elo"] is None and record["matrix"]["wins"] == [[0, 4], [0, 0]]
    assert (out / "league.png").is_file()
