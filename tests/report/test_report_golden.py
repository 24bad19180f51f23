"""Golden files: round trip, what they hold, tolerance, and the golden/verify exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from report_fixture_run import fake_run  # noqa: F401  (fixture)

from uavspec.cli import main
from uavspec.errors import UavspecError
from uavspec.report.golden import (
    compare,
    golden_numbers,
    load_golden,
    make_golden,
    verify_run,
    write_golden,
)
from uavspec.report.results import load_results


def _edit(run: Path, change) -> None:  # type: ignore[no-untyped-def]
    data = json.loads((run / "results.json").read_text())
    change(data)
    (run / "results.json").write_text(json.dumps(data))


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_round_trip_is_exact(fake_run: Path, tmp_path: Path, suffix: str) -> None:  # noqa: F811
    path = write_golden(fake_run, tmp_path / f"golden{suffix}")
    golden = load_golden(path)
    assert golden["numbers"] == golden_numbers(load_results(fake_run))
    assert golden["tolerance"]["rtol"] == 1e-9 and golden["tolerance"]["atol"] == 1e-9
    assert "identical numbers" in golden["tolerance"]["note"]
    assert compare(golden, load_results(fake_run)) == []


def test_golden_holds_the_key_numbers_and_no_timing(fake_run: Path) -> None:  # noqa: F811
    results = load_results(fake_run)
    numbers = golden_numbers(results)["algorithms"]["reinforce"]
    trees = results["algorithms"]["reinforce"]["stages"][1]
    assert numbers["stages"]["trees"] == {
        "selected_slot": 1,
        "selected_objective": trees["trials"][1]["objective"],
        "trials": {
            str(t["slot"]): {"state": t["state"], "seed": t["seed"], "objective": t["objective"]}
            for t in trees["trials"]
        },
    }
    evaluation = numbers["evaluation"]
    assert evaluation["outcomes"] == {
        "success": 7, "crash_ground": 1, "crash_obstacle": 1, "out_of_bounds": 0, "timeout": 1,
    }  # fmt: skip
    assert (evaluation["successes"], evaluation["success_rate"]) == (7, 0.7)
    assert "trajectories" not in evaluation and "obstacles" not in evaluation
    assert "timing" not in json.dumps(numbers)
    assert golden_numbers(results)["algorithms"]["ppo"]["seed_repeats"]["success_rates"] == [
        0.6, 0.7, 0.8,
    ]  # fmt: skip


def test_tolerance_decides(fake_run: Path, tmp_path: Path) -> None:  # noqa: F811
    golden = make_golden(load_results(fake_run), rtol=1e-6, atol=0.0)
    base = golden["numbers"]["algorithms"]["ppo"]["evaluation"]["mean_return"]

    def nudge(factor: float) -> list:
        def change(data: dict) -> None:
            data["algorithms"]["ppo"]["evaluation"]["mean_return"] = base * factor

        _edit(fake_run, change)
        return compare(golden, load_results(fake_run))

    assert nudge(1 + 5e-7) == []
    differences = nudge(1 + 5e-6)
    assert [d.path for d in differences] == ["algorithms.ppo.evaluation.mean_return"]
    assert differences[0].golden == base and differences[0].actual == base * (1 + 5e-6)
    assert differences[0].reason.startswith("|diff| ")
    assert compare(golden, load_results(fake_run), rtol=1e-4) == []


def test_states_missing_keys_and_nan(fake_run: Path) -> None:  # noqa: F811
    golden = make_golden(load_results(fake_run))

    def change(data: dict) -> None:
        stage = data["algorithms"]["ppo"]["stages"][0]
        stage["trials"][0]["state"] = "PRUNED"
        stage["trials"][2]["objective"] = float("nan")
        del data["algorithms"]["reinforce"]["evaluation"]["mean_length"]
        data["algorithms"]["ppo"]["evaluation"]["outcomes"]["new_outcome"] = 0

    _edit(fake_run, change)
    differences = {d.path: d.reason for d in compare(golden, load_results(fake_run))}
    assert differences == {
        "algorithms.ppo.stages.open_field.trials.0.state": "not equal",
        "algorithms.ppo.stages.open_field.trials.2.objective": "NaN on one side",
        "algorithms.reinforce.evaluation.mean_length": "not in the run",
        "algorithms.ppo.evaluation.outcomes.new_outcome": "not in the golden file",
    }


def test_bad_golden_files(tmp_path: Path) -> None:
    with pytest.raises(UavspecError, match="does not exist"):
        load_golden(tmp_path / "none.yaml")
    (tmp_path / "g.yaml").write_text(yaml.safe_dump({"format": 9}))
    with pytest.raises(UavspecError, match="format must be 1, but got format=9"):
        load_golden(tmp_path / "g.yaml")
    (tmp_path / "g.yaml").write_text("a: [")
    with pytest.raises(UavspecError, match="cannot be parsed"):
        load_golden(tmp_path / "g.yaml")
    with pytest.raises(UavspecError, match="rtol and atol must be >= 0"):
        make_golden({"algorithms": {}}, rtol=-1.0)


def test_golden_and_verify_commands(
    fake_run: Path,  # noqa: F811
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
) -> None:
    golden = tmp_path / "golden.yaml"
    assert main(["golden", str(fake_run), "--out", str(golden)]) == 0
    assert golden.read_text().startswith("# uavspec golden results")
    assert main(["verify", str(fake_run), "--golden", str(golden)]) == 0
    assert "matches" in capsys.readouterr().out

    def change(data: dict) -> None:
        data["algorithms"]["ppo"]["evaluation"]["successes"] = 6

    _edit(fake_run, change)
    assert main(["verify", str(fake_run), "--golden", str(golden)]) == 1
    out = capsys.readouterr().out
    assert "1 difference(s)" in out and "algorithms.ppo.evaluation.successes" in out
    assert main(["verify", str(fake_run), "--golden", str(tmp_path / "none.yaml")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["verify", str(tmp_path / "norun"), "--golden", str(golden)]) == 2
    assert main(["golden", str(tmp_path / "norun"), "--out", str(golden)]) == 2


def test_verify_run_returns_the_document(fake_run: Path, tmp_path: Path) -> None:  # noqa: F811
    path = write_golden(fake_run, tmp_path / "g.json", rtol=0.0, atol=0.0)
    differences, golden = verify_run(fake_run, path)
    assert differences == [] and golden["tolerance"]["rtol"] == 0.0
