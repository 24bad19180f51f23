"""The self-play loop: deterministic per seed, resumable after any round, archive and pool
history written, the round's metrics what PPO and the games produced."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from fleet_studies import tiny_study

from uavspec.selfplay.archive import Archive, PoolHistory
from uavspec.selfplay.loop import SelfPlayRun, win_rates
from uavspec.selfplay.play import GameResults
from uavspec.selfplay.policy_io import load_policy

SCRATCH_STUDY = {
    "pretrain": None,
    "self_play": {"initial": ["scratch"], "pool": {"pb": 1, "db": 1}, "evaluation_games": 2},
}


def _files(folder: Path) -> dict[str, str]:
    return {
        name: (folder / name).read_text(encoding="utf-8")
        for name in ("rounds.jsonl", "curve.jsonl", "archive.json", "pool_history.json")
    }


def test_same_seed_same_rounds_pool_history_and_policy(tmp_path: Path) -> None:
    study = tiny_study(**SCRATCH_STUDY)
    SelfPlayRun(study, tmp_path / "a").run()
    SelfPlayRun(study, tmp_path / "b").run()
    assert _files(tmp_path / "a") == _files(tmp_path / "b")
    net_a, _ = load_policy(tmp_path / "a" / "final.pt")
    net_b, _ = load_policy(tmp_path / "b" / "final.pt")
    for (name, a), (_, b) in zip(
        net_a.state_dict().items(), net_b.state_dict().items(), strict=True
    ):
        assert torch.equal(a, b), name


def test_another_seed_another_history(tmp_path: Path) -> None:
    SelfPlayRun(tiny_study(**SCRATCH_STUDY), tmp_path / "a").run()
    SelfPlayRun(tiny_study(**SCRATCH_STUDY, seed=4), tmp_path / "b").run()
    assert _files(tmp_path / "a")["rounds.jsonl"] != _files(tmp_path / "b")["rounds.jsonl"]


def test_a_run_stopped_after_a_round_resumes_to_the_same_numbers(tmp_path: Path) -> None:
    study = tiny_study(**SCRATCH_STUDY)
    SelfPlayRun(study, tmp_path / "whole").run()
    stopped = SelfPlayRun(study, tmp_path / "resumed")
    stopped.play_round(1)
    # a half-written line of round 2 (the process died while appending) is dropped on resume
    with (tmp_path / "resumed" / "rounds.jsonl").open("a") as out:
        out.write(json.dumps({"round": 2, "partial": True}) + "\n")
    resumed = SelfPlayRun(study, tmp_path / "resumed")
    assert resumed.next_round == 2
    resumed.run()
    assert _files(tmp_path / "whole") == _files(tmp_path / "resumed")


def test_rounds_record_metrics_pool_and_archive(tmp_path: Path) -> None:
    study = tiny_study(**SCRATCH_STUDY)
    archive = SelfPlayRun(study, tmp_path).run()
    lines = [json.loads(line) for line in (tmp_path / "rounds.jsonl").read_text().splitlines()]
    assert [line["round"] for line in lines] == [1, 2, 3]
    history = PoolHistory.load(tmp_path / "pool_history.json")
    assert [r.round for r in history.rounds] == [1, 2, 3]
    curve = [json.loads(line) for line in (tmp_path / "curve.jsonl").read_text().splitlines()]
    assert [point["round"] for point in curve] == [0, 2]  # before the first round, then every 2
    assert all(0.0 <= point["win"] <= 1.0 for point in curve)
    assert list((tmp_path / "tb").glob("events.out.tfevents.*"))
    first = lines[0]
    assert first["pool"] == ["scratch"]  # the archive starts with the initial policy
    assert set(first["win_rate_by_opponent"]) == {"scratch"}
    assert 0.0 <= first["losses/unordinary_fraction"] <= 1.0
    assert first["losses/policy_loss_var"] >= 0.0
    assert first["samples"] == first["step"] > 0
    assert lines[-1]["step"] == sum(line["samples"] for line in lines)
    saved = Archive.load(tmp_path / "archive.json")
    assert saved.names == archive.names
    archived = [line["round"] for line in lines if line["archived"]]
    assert [e.round for e in saved.learned()][1:] == archived
    for entry in saved.learned():
        assert (tmp_path / entry.path).is_file()
        assert 0.0 <= entry.performance <= 1.0


def test_win_rates_count_draws_half() -> None:
    results = GameResults(
        winner=np.array([0, 1, 2, 0]),
        score=np.zeros((4, 2)),
        stats={},
        steps=np.ones(4, dtype=np.int64),
    )
    assert win_rates(["a", "a", "b", "b"], results) == {"a": 0.5, "b": 0.75}


def test_an_unknown_opponent_name_in_a_pool_is_an_error_before_any_game(tmp_path: Path) -> None:
    study = tiny_study(
        pretrain=None,
        self_play={"initial": ["scratch", "no_such_script"], "scripts": ["no_such_script"]},
    )
    with pytest.raises(Exception, match="no_such_script"):
        SelfPlayRun(study, tmp_path).run()


@pytest.mark.parametrize("strategy", ["uniform", "window"])
def test_random_draws_decide_archiving_on_the_members_met(strategy: str, tmp_path: Path) -> None:
    """Uniform and window draws leave some pool members without a game in a round; the archive
    rule then looks at those the learner met (a pool's draws meet every member)."""
    study = tiny_study(
        pretrain=None, self_play={"initial": ["scratch"], "opponents": strategy, "window": 3}
    )
    study = study.model_copy(update={"ppo": study.ppo.model_copy(update={"rounds": 8, "games": 4})})
    SelfPlayRun(study, tmp_path).run()
    history = PoolHistory.load(tmp_path / "pool_history.json")
    assert any(len(set(r.pool) - set(r.opponents)) > 0 for r in history.rounds)  # some unmet


def test_a_recurrent_policy_trains_on_the_state_each_step_was_taken_in(tmp_path: Path) -> None:
    study = tiny_study(**SCRATCH_STUDY)
    net = study.ppo.net.model_copy(update={"lstm": 8})
    study = study.model_copy(update={"ppo": study.ppo.model_copy(update={"net": net, "rounds": 2})})
    SelfPlayRun(study, tmp_path).run()
    policy, _ = load_policy(tmp_path / "final.pt")
    assert policy.lstm is not None
    lines = [json.loads(line) for line in (tmp_path / "rounds.jsonl").read_text().splitlines()]
    assert all(np.isfinite(line["losses/policy_loss"]) for line in lines)
