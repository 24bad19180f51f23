"""Tables built from a fake run: each value lands in its row and column."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from report_fixture_run import fake_run  # noqa: F401  (fixture)

from uavspec.errors import UavspecError
from uavspec.report.paper import paper_table
from uavspec.report.results import load_results, read_curves
from uavspec.report.table import Seconds, Table
from uavspec.report.tables import (
    comparison_table,
    decision_note,
    effectiveness_table,
    flatten,
    hyperparameter_table,
    mean_results_table,
    seed_repeats_table,
    training_tables,
)
from uavspec.report.transfer import transfer_table


def _column_means(run: Path, trials: list[dict], metric: str) -> list[float]:
    """Means computed here from the raw lines, independently of the report code."""
    means = []
    for trial in trials:
        rows = [json.loads(x) for x in (run / trial["metrics_file"]).read_text().splitlines()]
        values = [r[metric] for r in rows if isinstance(r.get(metric), float)]
        means.append(float(np.mean(values)))
    return means


def test_hyperparameter_table_puts_each_trial_in_its_column(fake_run: Path) -> None:  # noqa: F811
    stage = load_results(fake_run)["algorithms"]["ppo"]["stages"][1]
    table = hyperparameter_table("ppo", stage)
    assert table.header == ("Parameter", "Slot 0", "Slot 1 (selected)", "Slot 2")
    lrs = tuple(t["params"]["learning_rate"] for t in stage["trials"])
    assert table.rows[2] == ("learning_rate *", *lrs)
    assert table.rows[0] == ("seed", "1000", "1001", "1002")
    assert table.cell("init_from", "Slot 2") == "tb/open_field/ppo/slot-1/checkpoint.pt"
    assert table.cell("actor.hidden", "Slot 0") == "[16, 16]"
    assert [r[0] for r in table.rows[3:]] == [
        "num_envs",  # budget keys first
        "actor.hidden",
    ]  # set_by_spec: gamma and actor.activation were left at their defaults
    assert table.key == "s2_trees_ppo_hyperparameters"
    assert any("s2_trees_ppo_hyperparameters_all" in n for n in table.notes)
    assert any("set by the spec or the stage" in n for n in table.notes)


def test_full_hyperparameter_table_lists_every_resolved_value(fake_run: Path) -> None:  # noqa: F811
    stage = load_results(fake_run)["algorithms"]["ppo"]["stages"][1]
    table = hyperparameter_table("ppo", stage, full=True)
    assert table.key == "s2_trees_ppo_hyperparameters_all"
    assert [r[0] for r in table.rows[3:]] == [
        "num_envs",
        "actor.activation",
        "actor.hidden",
        "gamma",
    ]


def test_results_without_set_by_spec_show_the_values_that_differ_from_defaults(
    fake_run: Path,  # noqa: F811
) -> None:
    """Results written before ``set_by_spec``: reinforce's defaults are gamma 0.99, tanh,
    16 envs and [64, 64]; the fixture's 4 envs and [16, 16] differ."""
    stage = load_results(fake_run)["algorithms"]["reinforce"]["stages"][0]
    table = hyperparameter_table("reinforce", stage)
    names = [r[0] for r in table.rows]
    assert names == ["seed", "init_from", "learning_rate *", "num_envs", "actor.hidden"]
    assert "gamma" not in names and "actor.activation" not in names
    assert any("differ from the algorithm's defaults" in n for n in table.notes)


def test_mean_results_are_curve_means_and_timing_is_marked(fake_run: Path) -> None:  # noqa: F811
    results = load_results(fake_run)
    stage = results["algorithms"]["ppo"]["stages"][0]
    table = mean_results_table(fake_run, "ppo", stage)
    trials = stage["trials"]
    for metric, label in [
        ("charts/episodic_return", "Cumulative reward (mean episodic return)"),
        ("losses/policy_loss", "Policy loss"),  # the last step is "nan" and is skipped
        ("losses/entropy", "Entropy (exploration)"),
    ]:
        row = next(r for r in table.rows if r[0] == label)
        np.testing.assert_allclose(row[1:], _column_means(fake_run, trials, metric), rtol=1e-12)
    assert table.rows[0] == ("State", "COMPLETE", "COMPLETE", "COMPLETE")
    assert table.rows[1] == (
        "Objective (eval/success_rate, max, last 2)",
        *(t["objective"] for t in trials),
    )
    wall = table.cell("Compute time (min:s) †", "Slot 1 (selected)")
    assert isinstance(wall, Seconds) and wall == trials[1]["timing"]["wall_time_s"]
    assert table.cell("GPU utilisation (%) †", "Slot 0") is None
    assert "Action std (exploration)" not in [r[0] for r in table.rows]  # ppo logs no std


def test_failed_trial_shows_state_and_reason(fake_run: Path) -> None:  # noqa: F811
    stage = load_results(fake_run)["algorithms"]["reinforce"]["stages"][1]
    table = mean_results_table(fake_run, "reinforce", stage)
    assert table.rows[0] == ("State", "COMPLETE", "COMPLETE", "FAIL")
    assert table.cell("Objective (eval/success_rate, max, last 2)", "Slot 2") is None
    assert any("slot 2: diverged: losses/policy_loss is nan" in n for n in table.notes)
    assert "Optuna study fake:reinforce:trees: 3 of 3 planned trials." in table.notes


def test_comparison_table_holds_each_algorithms_selected_trial(fake_run: Path) -> None:  # noqa: F811
    results = load_results(fake_run)
    table = comparison_table(fake_run, results, "trees")
    assert table.header == ("Metric", "ppo", "reinforce")
    assert table.rows[0] == ("Selected slot", 1, 1)
    chosen = [results["algorithms"][a]["stages"][1]["trials"][1] for a in ("ppo", "reinforce")]
    assert table.rows[1][1:] == tuple(t["objective"] for t in chosen)
    expected = [_column_means(fake_run, [t], "charts/episode_length")[0] for t in chosen]
    np.testing.assert_allclose(table.cell("Episode length (steps)", "ppo"), expected[0])
    np.testing.assert_allclose(table.cell("Episode length (steps)", "reinforce"), expected[1])
    assert table.cell("Entropy (exploration)", "reinforce") is None


def test_effectiveness_table_counts_and_interval(fake_run: Path) -> None:  # noqa: F811
    table = effectiveness_table(load_results(fake_run))
    assert table is not None
    column = [r[1] for r in table.rows]
    assert column == [
        "unseen_ppo", 10, 7, 3, 0.7, 0.3968, 0.8922, "wilson", 1, 1, 0, 1,
        load_results(fake_run)["algorithms"]["ppo"]["evaluation"]["mean_return"],
        81.5, 8.15, 12.25, 0.0125,
    ]  # fmt: skip


def test_seed_repeats_table(fake_run: Path) -> None:  # noqa: F811
    table = seed_repeats_table(load_results(fake_run))
    assert table is not None
    assert table.rows == (
        ("ppo", "1", 0.6),
        ("ppo", "2", 0.7),
        ("ppo", "3", 0.8),
        ("ppo", "mean", 0.7),
        ("ppo", "interval low", 0.45),
        ("ppo", "interval high", 0.95),
    )


def test_training_tables_order(fake_run: Path) -> None:  # noqa: F811
    keys = [t.key for t in training_tables(fake_run, load_results(fake_run))]
    assert keys == [
        "s1_open-field_ppo_hyperparameters",
        "s1_open-field_ppo_results",
        "s1_open-field_reinforce_hyperparameters",
        "s1_open-field_reinforce_results",
        "s1_open-field_comparison",
        "s2_trees_ppo_hyperparameters",
        "s2_trees_ppo_results",
        "s2_trees_reinforce_hyperparameters",
        "s2_trees_reinforce_results",
        "s2_trees_comparison",
    ]


def test_one_algorithm_has_no_comparison_table(fake_run: Path) -> None:  # noqa: F811
    results = load_results(fake_run)
    del results["algorithms"]["reinforce"]
    keys = [t.key for t in training_tables(fake_run, results)]
    assert keys == [
        "s1_open-field_ppo_hyperparameters",
        "s1_open-field_ppo_results",
        "s2_trees_ppo_hyperparameters",
        "s2_trees_ppo_results",
    ]


def test_transfer_table_puts_the_carried_policy_beside_the_trained_one(
    fake_run: Path,  # noqa: F811
) -> None:
    results = load_results(fake_run)
    assert transfer_table(results, "open_field") is None  # nothing carried into stage 1
    table = transfer_table(results, "trees")
    assert table is not None and table.key == "s2_trees_transfer"
    assert table.header == ("Metric", "ppo", "reinforce")
    trial = results["algorithms"]["ppo"]["stages"][1]["trials"][1]  # the selected slot
    before, after = trial["carried_evaluation"], trial["evaluations"][-1]
    assert table.cell("Carried from", "ppo") == "open_field (selected trial)"
    assert table.cell("Success rate, carried (step 0)", "ppo") == before["success_rate"]
    assert table.cell("Success rate, after training", "ppo") == after["success_rate"]
    change = table.cell("Success rate, change", "ppo")
    assert change == pytest.approx(after["success_rate"] - before["success_rate"])
    for trial in results["algorithms"]["ppo"]["stages"][1]["trials"]:
        trial["carried_evaluation"] = None  # results written before the step-0 evaluation
    assert transfer_table(results, "trees").header == ("Metric", "reinforce")


def test_paper_numbers_beside_the_run(fake_run: Path) -> None:  # noqa: F811
    results = load_results(fake_run)
    paper = {
        "source": "Table 17",
        "evaluation": {"ppo": {"success_rate": 0.71, "successes": 71}},
        "stages": {"trees": {"reinforce": {"objective": 0.5}}},
    }
    table = paper_table(fake_run, results, paper)
    assert table is not None
    objective = results["algorithms"]["reinforce"]["stages"][1]["trials"][1]["objective"]
    assert table.rows[0] == ("ppo", "evaluation: success_rate", 0.71, 0.7, pytest.approx(-0.01))
    assert table.rows[1] == ("ppo", "evaluation: successes", 71, 7, -64.0)
    assert table.rows[2][:4] == ("reinforce", "trees: objective", 0.5, objective)
    assert table.notes == ("Paper numbers from the spec's report.paper: Table 17.",)
    assert paper_table(fake_run, results, {}) is None


def test_flatten_nested_config() -> None:
    assert flatten({"a": {"b": [1, 2], "c": None}, "d": 0.5, "e": (3,)}) == {
        "a.b": "[1, 2]",
        "a.c": "none",
        "d": 0.5,
        "e": "[3]",
    }


def test_table_rejects_ragged_rows() -> None:
    with pytest.raises(ValueError, match="row 0 of table 'x' must have 2 cells, but got 1"):
        Table("x", "t", ("a", "b"), (("only",),))


def test_bad_results_files_name_the_problem(tmp_path: Path) -> None:
    with pytest.raises(UavspecError, match=r"results\.json does not exist"):
        load_results(tmp_path)
    (tmp_path / "results.json").write_text('{"schema": 2}')
    with pytest.raises(UavspecError, match="schema must be 1, but got schema=2"):
        load_results(tmp_path)
    (tmp_path / "results.json").write_text(
        '{"schema": 1, "spec": {"name": "x"}, "algorithms":'
        ' {"a": {"stages": [{"name": "s", "trials": [{}]}]}}}'
    )
    with pytest.raises(UavspecError, match=r"algorithms\.a\.stages\.0\.trials\.0\.slot is missing"):
        load_results(tmp_path)
    (tmp_path / "results.json").write_text("{not json")
    with pytest.raises(UavspecError, match="invalid JSON"):
        load_results(tmp_path)


def test_read_curves_skips_non_finite(tmp_path: Path) -> None:
    path = tmp_path / "metrics.jsonl"
    path.write_text('{"step": 1, "a": 1.5, "b": "nan"}\n\n{"step": 2, "a": 2.5, "b": 3}\n')
    assert read_curves(path) == {"a": [(1, 1.5), (2, 2.5)], "b": [(2, 3.0)]}
    assert read_curves(tmp_path / "none.jsonl") == {}


def test_decision_note_says_when_the_metric_alone_did_not_decide() -> None:
    rule = {"metric": "eval/success_rate"}
    stage = {"selected_slot": 1, "select": rule}
    assert decision_note({**stage, "decided_by": "eval/success_rate"}) is None
    assert decision_note(stage) is None  # results written before decided_by existed
    note = decision_note({**stage, "decided_by": "charts/episodic_return"})
    assert note == (
        "Slot 1 selected by the tie-breaker charts/episodic_return: eval/success_rate tied."
    )
    assert "pinned by select.slot" in str(decision_note({**stage, "decided_by": "slot"}))
    assert "slot order" in str(decision_note({**stage, "decided_by": "slot order"}))
