"""A fleet study's seeds as work units: shared by local jobs and workers, the same numbers as
one run per seed, aggregated with an interval over seeds and games."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from fleet_studies import tiny_study

from uavspec.cli import main

STUDY = {
    "pretrain": None,
    "self_play": {"initial": ["scratch"], "pool": {"pb": 1, "db": 1}, "evaluation_games": 1},
}


def _spec(tmp_path: Path, **extra: object) -> Path:
    data = tiny_study(**STUDY).model_dump(mode="json")
    data["ppo"]["rounds"] = 2
    data.update(extra)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def test_two_jobs_run_each_seed_once_with_the_numbers_of_one_run(tmp_path: Path) -> None:
    spec = _spec(tmp_path, seeds=[0, 1])
    out = tmp_path / "run"
    assert main(["run", str(spec), "--out", str(out), "--jobs", "2", "--no-progress", "-q"]) == 0
    results = json.loads((out / "results.json").read_text())
    assert results["seeds"] == [0, 1] and sorted(results["runs"]) == ["seed-0", "seed-1"]
    low, high = results["win_interval"]
    assert low <= results["test"]["win"] <= high
    # seed 1 alone, in one process, gives the same rounds and test
    (tmp_path / "single").mkdir()
    single = _spec(tmp_path / "single")
    alone = tmp_path / "alone"
    assert (
        main(["run", str(single), "--set", "seed=1", "--out", str(alone), "--no-progress", "-q"])
        == 0
    )
    for name in ("self_play/rounds.jsonl", "self_play/pool_history.json", "test.json"):
        assert (out / "seed-1" / name).read_text() == (alone / name).read_text(), name
    assert main(["verify", str(out), "--golden", str(_golden(out, tmp_path))]) == 0


def _golden(run: Path, tmp_path: Path) -> Path:
    path = tmp_path / "golden.yaml"
    assert main(["golden", str(run), "--out", str(path)]) == 0
    return path


def test_a_worker_takes_the_seeds_and_run_then_only_aggregates(tmp_path: Path) -> None:
    spec = _spec(tmp_path, seeds=[3, 4])
    out = tmp_path / "run"
    url = f"sqlite:///{out / 'optuna.db'}"
    out.mkdir()
    assert (
        main(["worker", str(spec), "--storage", url, "--out", str(out), "--no-progress", "-q"]) == 0
    )
    assert (out / "seed-3" / "results.json").is_file() and (
        out / "seed-4" / "results.json"
    ).is_file()
    stamp = (out / "seed-3" / "results.json").stat().st_mtime_ns
    assert main(["run", str(spec), "--storage", url, "--out", str(out), "--no-progress", "-q"]) == 0
    assert (out / "seed-3" / "results.json").stat().st_mtime_ns == stamp  # nothing ran again
    assert json.loads((out / "results.json").read_text())["seeds"] == [3, 4]


def test_one_seed_refuses_jobs_and_a_worker_needs_seeds(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = _spec(tmp_path)
    assert main(["run", str(spec), "--out", str(tmp_path / "r"), "--jobs", "2"]) == 2
    assert "seeds: [...]" in capsys.readouterr().err
    assert (
        main(["worker", str(spec), "--storage", "sqlite:///x.db", "--out", str(tmp_path / "w")])
        == 2
    )
