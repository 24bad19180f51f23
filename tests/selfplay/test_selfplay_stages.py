"""Behaviour cloning, the PPO update's self-play metrics, the panel test and the fleet spec."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from fleet_studies import tiny_study

from uavspec.cli import main
from uavspec.errors import SpecError
from uavspec.fleet.env import BatchedFleet
from uavspec.selfplay.evaluate import TABLE_FIELDS, panel_names, play_test_games
from uavspec.selfplay.opponents import ScriptOpponent
from uavspec.selfplay.play import play_games
from uavspec.selfplay.policy_io import build_policy, derived_seed, sizes_of
from uavspec.selfplay.pools import spread
from uavspec.selfplay.pretrain import record_teacher, run_pretrain
from uavspec.selfplay.rollout import LearnerActor, collect
from uavspec.selfplay.scripts import script_named
from uavspec.selfplay.spec import load_fleet_study
from uavspec.selfplay.update import ppo_update


def _net(study):  # type: ignore[no-untyped-def]
    probe = BatchedFleet(study.game, 1, 0).reset()["red"]
    return build_policy(sizes_of(probe), study.ppo.net, torch.Generator().manual_seed(0))


def test_cloning_fits_the_teacher_and_a_finished_stage_is_reused(tmp_path: Path) -> None:
    study = tiny_study(
        pretrain={"games": 8, "epochs": 30, "test_games": 4, "minibatch": 64, "held_out": 0.25}
    )
    net, report = run_pretrain(study, tmp_path)
    assert report["dropped"] == 0  # the scripts' commands are all allowed by the masks
    teacher = record_teacher(study, 6, derived_seed(study.seed, 31))  # the 6 training games
    assert report["samples"] == len(teacher) > 0
    first, last = report["history"][0], report["history"][-1]
    assert last["loss"] < 0.7 * first["loss"]
    assert last["accuracy/joint"] > first["accuracy/joint"]
    assert set(report["held_out"]) >= {"accuracy/type", "accuracy/unit", "accuracy/joint"}
    assert set(report["versus_teacher"]) == set(TABLE_FIELDS)
    again, report_again = run_pretrain(study, tmp_path)
    assert report_again == json.loads(json.dumps(report))
    for a, b in zip(net.state_dict().values(), again.state_dict().values(), strict=True):
        assert torch.equal(a, b)


def test_collect_keeps_live_steps_and_ends_each_game_with_a_terminal_step() -> None:
    study = tiny_study()
    env = BatchedFleet(study.game, 4, 0)
    net = _net(study)
    learner = LearnerActor(net, 4, generator=torch.Generator().manual_seed(1))
    blue = [ScriptOpponent(script_named("idle", study), study.game, 1, np.arange(4))]
    samples, results = collect(env, learner, blue, gamma=0.9, gae_lambda=1.0)
    assert len(samples) == int(results.steps.sum()) == 4 * study.game.decision_steps
    # λ = 1: the returns are the discounted sums of rewards to the game's end (no bootstrap)
    steps = study.game.decision_steps
    rewards = samples.rewards.reshape(steps, 4)
    returns = samples.returns.reshape(steps, 4)
    np.testing.assert_allclose(returns[-1], rewards[-1], atol=1e-6)
    np.testing.assert_allclose(returns[:-1], rewards[:-1] + 0.9 * returns[1:], atol=1e-6)
    assert rewards[-1].any()  # the end of a game pays its win / loss


def test_the_update_reports_k_clip2_fraction_and_loss_variance() -> None:
    study = tiny_study()
    env = BatchedFleet(study.game, 4, 0)
    net = _net(study)
    learner = LearnerActor(net, 4, generator=torch.Generator().manual_seed(1))
    blue = [
        ScriptOpponent(script_named("air_to_air_cooperative", study), study.game, 1, np.arange(4))
    ]
    samples, _ = collect(env, learner, blue, gamma=0.99, gae_lambda=0.95)
    ppo = study.ppo.model_copy(update={"learning_rate": 0.05, "update_epochs": 4})
    metrics = ppo_update(
        net,
        torch.optim.Adam(net.parameters(), lr=0.05),
        samples,
        ppo,
        generator=torch.Generator().manual_seed(0),
    )
    assert 0.0 < metrics["losses/unordinary_fraction"] <= 1.0  # a large step moves the ratios
    assert metrics["losses/policy_loss_var"] > 0.0
    assert 0.0 <= metrics["losses/dual_clip_fraction"] <= 1.0
    clip = ppo.model_copy(update={"dual_clip": None})
    plain = ppo_update(
        net,
        torch.optim.Adam(net.parameters(), lr=0.05),
        samples,
        clip,
        generator=torch.Generator().manual_seed(0),
    )
    assert plain["losses/dual_clip_fraction"] == 0.0


def test_play_games_refuses_opponents_that_do_not_cover_every_game() -> None:
    study = tiny_study()
    env = BatchedFleet(study.game, 4, 0)
    idle = script_named("idle", study)
    red = [ScriptOpponent(idle, study.game, 0, np.arange(4))]
    with pytest.raises(ValueError, match="cover each of the 4 games"):
        play_games(env, red, [ScriptOpponent(idle, study.game, 1, np.arange(3))])


def test_spread_is_even_and_in_order() -> None:
    assert spread(["a", "b", "c"], 7) == ["a", "a", "a", "b", "b", "c", "c"]


def test_panel_test_reports_table_two_fields_per_game() -> None:
    study = tiny_study()
    games = play_test_games(study, "air_to_air_cooperative", panel_names(study), 8, 0)
    per_game = games.per_game()
    assert set(per_game) == set(TABLE_FIELDS)
    assert all(len(v) == 8 for v in per_game.values())
    assert games.opponents == [n for n in panel_names(study) for _ in range(2)]
    again = play_test_games(study, "air_to_air_cooperative", panel_names(study), 8, 0).per_game()
    for name in TABLE_FIELDS:
        np.testing.assert_array_equal(per_game[name], again[name])


def test_bad_fleet_spec_names_file_line_and_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "bad.yaml"
    spec.write_text(
        "name: bad\ngame: {}\nppo:\n  rounds: 0\nself_play:\n  initial: [pretrained]\n"
        "  scripts: [air_to_air_cooperativ]\n  scripted_share: 0.5\n",
        encoding="utf-8",
    )
    with pytest.raises(SpecError) as error:
        load_fleet_study(spec)
    assert any(p.line == 4 and p.key == "ppo.rounds" for p in error.value.problems)
    spec.write_text(
        "name: bad\ngame: {}\nself_play:\n  initial: [pretrained]\n"
        "  scripts: [air_to_air_cooperativ]\n  scripted_share: 0.5\n",
        encoding="utf-8",
    )
    with pytest.raises(SpecError) as error:
        load_fleet_study(spec)
    messages = [str(p) for p in error.value.problems]
    assert any(":5:" in m and "did you mean" in m.lower() for m in messages), messages
    assert any(":4:" in m and "pretrain section" in m for m in messages), messages
    assert main(["run", str(spec), "--out", str(tmp_path / "run")]) == 2
    assert "bad.yaml:5:" in capsys.readouterr().err


def test_every_committed_song2023_study_loads() -> None:
    files = sorted(Path("specs/song2023").glob("*.yaml"))
    studies = [load_fleet_study(f) for f in files if not f.name.startswith("game_")]
    assert len({s.name for s in studies}) == len(studies) >= 9


def test_a_head_no_command_uses_has_no_accuracy_rather_than_nan() -> None:
    from uavspec.selfplay.pretrain import accuracy, clone, select

    study = tiny_study()
    demos = record_teacher(study, 2, 0)
    no_attack = select(demos, np.flatnonzero(demos.actions[:, 0] != 5))
    net = _net(study)
    assert accuracy(net, no_attack)["accuracy/target"] is None
    history = clone(
        net,
        no_attack,
        epochs=1,
        minibatch=8,
        learning_rate=1e-3,
        generator=torch.Generator().manual_seed(0),
    )
    assert history[0]["accuracy/target"] is None
    assert history[0]["accuracy/type"] is not None
    json.dumps(history, allow_nan=False)


def test_validate_describes_a_fleet_study_and_a_bare_game(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["validate", "specs/song2023/pbdb.yaml"]) == 0
    out = capsys.readouterr().out
    assert "clip2 (tau = 3)" in out and "opponents pb_db (pb 2, db 2)" in out
    assert main(["validate", "specs/song2023/game_full.yaml"]) == 0
    assert "16 fighters (8 air-to-air" in capsys.readouterr().out
