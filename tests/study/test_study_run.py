"""Whole tiny studies (2 stages x 2 trials x PPO and REINFORCE, ~1 s a trial): storage,
TensorBoard files, carry-over, matched seeds, determinism, divergence, exit codes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import optuna
import pytest
from optuna.trial import TrialState
from study_helpers import TINY, deterministic, differences, read_results, run_cli
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from uavspec.study import StudyFailed, run_study


@pytest.fixture(scope="module")
def twice(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """Two runs of the tiny study with the same spec and seed."""
    runs = []
    for name in ("a", "b"):
        out = tmp_path_factory.mktemp(name) / "run"
        run_study(TINY, out=out, progress=False, render=False)
        runs.append(out)
    return runs[0], runs[1]


def test_storage_has_the_planned_trials_per_stage(twice: tuple[Path, Path]) -> None:
    run = twice[0]
    storage = f"sqlite:///{run / 'optuna.db'}"
    names = sorted(s.study_name for s in optuna.get_all_study_summaries(storage))
    assert names == [f"tiny-study:{a}:{s}" for a in ("ppo", "reinforce") for s in ("full", "near")]
    study = optuna.load_study(study_name="tiny-study:ppo:near", storage=storage)
    assert study.user_attrs["stage"] == "near" and study.user_attrs["algorithm"] == "ppo"
    trials = study.get_trials()
    assert [t.state for t in trials] == [TrialState.COMPLETE] * 2
    assert sorted(t.user_attrs["slot"] for t in trials) == [0, 1]
    for trial in trials:
        assert set(trial.params) == {"learning_rate", "gae_lambda"}
        assert trial.user_attrs["params"] == trial.params
        assert {"seed", "checkpoint", "metrics_file", "evaluations", "worker"} <= set(
            trial.user_attrs
        )
        assert trial.value == trial.user_attrs["objective"]


def test_tensorboard_events_have_the_named_scalars(twice: tuple[Path, Path]) -> None:
    slot = twice[0] / "tb" / "full" / "ppo" / "slot-1"
    assert sorted(p.name for p in slot.iterdir() if not p.name.startswith("events")) == [
        "checkpoint.pt",
        "metrics.jsonl",
        "perf.jsonl",
    ]
    events = EventAccumulator(str(slot))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    expected = {
        "charts/episodic_return",
        "charts/episode_length",
        "losses/policy_loss",
        "losses/value_loss",
        "eval/success_rate",
        "eval/outcomes/success",  # evaluation episodes
        "charts/outcomes/timeout",  # training episodes
        "reward_terms/target_reached",
        "perf/sps",
    }
    assert expected <= tags


def _stages(results: dict[str, Any], label: str) -> list[dict[str, Any]]:
    stages: list[dict[str, Any]] = results["algorithms"][label]["stages"]
    return stages


def test_results_follow_the_plan(twice: tuple[Path, Path]) -> None:
    results = read_results(twice[0])
    assert results["schema"] == 1
    assert [s["name"] for s in results["stages"]] == ["near", "full"]
    for label in ("ppo", "reinforce"):
        near, full = _stages(results, label)
        assert [t["slot"] for t in near["trials"]] == [0, 1]
        assert [t["state"] for t in near["trials"] + full["trials"]] == ["COMPLETE"] * 4
        selected = near["trials"][near["selected_slot"]]
        objectives = [t["objective"] for t in near["trials"]]
        assert selected["objective"] == max(objectives)
        tied = len(set(objectives)) == 1  # no tie-breakers here: the lowest slot then
        assert near["decided_by"] == ("slot order" if tied else near["select"]["metric"])
        # carry-over: every trial of stage 2 starts from stage 1's selected checkpoint
        assert {t["init_from"] for t in full["trials"]} == {selected["checkpoint"]}
        assert all(t["init_from"] is None for t in near["trials"])
        steps = [e["step"] for e in near["trials"][0]["evaluations"]]
        assert steps[0] >= 512 and steps == sorted(steps)
        if label == "ppo":  # 8 envs x 32 steps per iteration: evaluations at 512 and 1024
            assert steps == [512, 1024]
        evaluation = results["algorithms"][label]["evaluation"]
        assert evaluation["episodes"] == 8
        assert sum(evaluation["outcomes"].values()) == 8
        assert len(evaluation["trajectories"]) == 2
        assert (twice[0] / selected["checkpoint"]).is_file()
    # matched seeds: slot k of a stage trains with the same seed for every algorithm
    for index in (0, 1):
        ppo = [t["seed"] for t in _stages(results, "ppo")[index]["trials"]]
        reinforce = [t["seed"] for t in _stages(results, "reinforce")[index]["trials"]]
        assert ppo == reinforce and len(set(ppo)) == 2


def _outcome_sets(metrics: dict[str, Any]) -> dict[str, float]:
    """Sum of each outcome set of one metrics mapping (charts/outcomes/*, eval/outcomes/*)."""
    sums: dict[str, float] = {}
    for key, value in metrics.items():
        prefix, _, name = key.partition("outcomes/")
        if name and prefix in ("charts/", "eval/"):
            sums[prefix] = sums.get(prefix, 0.0) + value
    assert not any(k.startswith("outcomes/") for k in metrics)
    return sums


def test_training_and_evaluation_outcomes_are_two_sets_summing_to_one(
    twice: tuple[Path, Path],
) -> None:
    results = read_results(twice[0])
    for label in ("ppo", "reinforce"):
        for stage in _stages(results, label):
            for trial in stage["trials"]:
                for evaluation in trial["evaluations"]:
                    sums = _outcome_sets(evaluation["metrics"])
                    assert sums == {"charts/": pytest.approx(1.0), "eval/": pytest.approx(1.0)}
                    rate = evaluation["metrics"]["eval/outcomes/success"]
                    assert rate == evaluation["success_rate"]
                sums = _outcome_sets(trial["final_metrics"])
                assert sums == {"charts/": pytest.approx(1.0), "eval/": pytest.approx(1.0)}


def test_a_carried_policy_is_evaluated_at_step_0_outside_the_objective(
    twice: tuple[Path, Path],
) -> None:
    """Stage 2's trials evaluate the carried checkpoint before training (step 0, logged in
    metrics.jsonl); stage 1 has nothing carried; the objective ignores the step-0 point."""
    results = read_results(twice[0])
    for label in ("ppo", "reinforce"):
        near, full = _stages(results, label)
        assert all(t["carried_evaluation"] is None for t in near["trials"])
        for trial in full["trials"]:
            carried = trial["carried_evaluation"]
            assert carried["step"] == 0 and carried["source"] == "eval"
            assert 0.0 <= carried["success_rate"] <= 1.0
            assert _outcome_sets(carried["metrics"]) == {"eval/": pytest.approx(1.0)}
            assert all(e["step"] > 0 for e in trial["evaluations"])
            last = trial["evaluations"][-1]["metrics"][full["select"]["metric"]]
            assert trial["objective"] == last  # last_k = 1: the step-0 point is not in it
            lines = (twice[0] / trial["metrics_file"]).read_text().splitlines()
            first = json.loads(lines[0])
            assert first["step"] == 0 and first["eval/success_rate"] == carried["success_rate"]
        for trial in near["trials"]:
            lines = (twice[0] / trial["metrics_file"]).read_text().splitlines()
            assert json.loads(lines[0])["step"] > 0


def test_two_runs_give_identical_results(twice: tuple[Path, Path]) -> None:
    a, b = (deterministic(read_results(run)) for run in twice)
    assert a == b
    assert read_results(twice[0])["timing"]["wall_time_s"] > 0


def test_rerun_of_a_finished_study_recomputes_nothing(twice: tuple[Path, Path]) -> None:
    before = read_results(twice[1])
    run_study(TINY, out=twice[1], progress=False, render=False)
    after = read_results(twice[1])
    assert deterministic(after) == deterministic(before)
    assert (
        after["algorithms"]["ppo"]["stages"][0]["trials"][0]["timing"]
        == (before["algorithms"]["ppo"]["stages"][0]["trials"][0]["timing"])
    )


def test_a_diverging_trial_fails_with_its_reason_and_the_study_goes_on(tmp_path: Path) -> None:
    overrides = {
        "algorithms": [{"kind": "ppo", "num_envs": 8, "num_steps": 32, "num_minibatches": 2}],
        "curriculum.stages.near.trials": 3,
        "curriculum.stages.near.sampler.kind": "random",
        "curriculum.stages.near.search": {
            "ppo": {"learning_rate": {"kind": "categorical", "choices": [1000.0, 3e-4]}}
        },
        "curriculum.stages.full.trials": 1,
    }
    _, results = run_study(TINY, out=tmp_path, overrides=overrides, progress=False, render=False)
    near, full = _stages(results, "ppo")
    states = {t["params"]["learning_rate"]: (t["state"], t["fail_reason"]) for t in near["trials"]}
    assert states[1000.0][0] == "FAIL" and states[1000.0][1].startswith("diverged: ")
    assert states[3e-4] == ("COMPLETE", None)
    assert near["trials"][near["selected_slot"]]["params"]["learning_rate"] == 3e-4
    assert [t["state"] for t in full["trials"]] == ["COMPLETE"]


def test_cli_exit_codes(tmp_path: Path) -> None:
    bad = run_cli("run", str(TINY), "--out", str(tmp_path), "--set", "curriculum.stages.0.trials=0")
    assert bad.returncode == 2
    assert "curriculum.stages.0.trials: must be >= 1, got 0" in bad.stderr
    assert "Traceback" not in bad.stderr
    failed = run_cli(
        "run",
        str(TINY),
        "--out",
        str(tmp_path / "failed"),
        "--no-progress",
        "--no-report",
        "--set",
        "algorithms=[{kind: ppo, num_envs: 8, num_steps: 32, learning_rate: 1000.0}]",
        "--set",
        "curriculum.stages.near.search={}",
        "--set",
        "curriculum.stages.near.trials=1",
    )
    assert failed.returncode == 1, failed.stderr
    assert "stage 'near' of 'ppo': all 1 trials failed" in failed.stderr
    results = read_results(tmp_path / "failed")
    assert results["algorithms"]["ppo"]["evaluation"] is None
    assert results["algorithms"]["ppo"]["stages"][1]["trials"] == []


def test_advance_ends_trials_once_the_stage_is_mastered(tmp_path: Path) -> None:
    overrides = {
        "algorithms": [{"kind": "ppo", "num_envs": 8, "num_steps": 32, "num_minibatches": 2}],
        "curriculum.stages.near.advance": {
            "metric": "episode_length",
            "threshold": 0,
            "episodes": 1,
        },
        "curriculum.stages.near.search": {"ppo": {"gae_lambda": {"kind": "fixed", "value": 0.9}}},
        "curriculum.stages.full.trials": 1,
    }
    _, results = run_study(TINY, out=tmp_path, overrides=overrides, progress=False, render=False)
    near, full = _stages(results, "ppo")
    assert [t["advanced_at"] for t in near["trials"]] == [512, 512]
    assert [len(t["evaluations"]) for t in near["trials"]] == [1, 1]
    assert [t["state"] for t in near["trials"]] == ["COMPLETE", "COMPLETE"]
    assert full["trials"][0]["advanced_at"] is None
    assert [e["step"] for e in full["trials"][0]["evaluations"]] == [512, 1024]


def test_seed_repeats_retrain_the_selected_chain(tmp_path: Path) -> None:
    overrides = {
        "algorithms": [{"kind": "ppo", "num_envs": 8, "num_steps": 32, "num_minibatches": 2}],
        "curriculum.stages.near.trials": 1,
        "curriculum.stages.near.search": {},
        "curriculum.stages.full.trials": 1,
        "evaluation.repeat_seeds": [11, 12],
    }
    _, results = run_study(TINY, out=tmp_path, overrides=overrides, progress=False, render=False)
    repeats = results["algorithms"]["ppo"]["seed_repeats"]
    assert repeats["seeds"] == [11, 12]
    rates = [e["success_rate"] for e in repeats["evaluations"]]
    assert repeats["success_rates"] == rates and repeats["mean"] == pytest.approx(sum(rates) / 2)
    assert repeats["pooled_episodes"] == 16
    assert all("trajectories" not in e for e in repeats["evaluations"])
    chain = tmp_path / "repeats" / "seed-12"
    assert sorted(p.name for p in chain.iterdir()) == ["full", "near", "ppo.evaluation.json"]
    stamp = (chain / "full" / "ppo" / "checkpoint.pt").stat().st_mtime_ns
    _, again = run_study(TINY, out=tmp_path, overrides=overrides, progress=False, render=False)
    assert again["algorithms"]["ppo"]["seed_repeats"] == repeats  # kept, not retrained
    assert (chain / "full" / "ppo" / "checkpoint.pt").stat().st_mtime_ns == stamp


def test_sampled_hyperparameters_the_config_rejects_fail_that_trial(tmp_path: Path) -> None:
    overrides = {
        "algorithms": [{"kind": "ppo", "num_envs": 8, "num_steps": 32}],
        "curriculum.stages.near.trials": 1,
        "curriculum.stages.near.search": {
            "ppo": {
                "num_steps": {"kind": "fixed", "value": 4},  # batch 8 x 4 = 32 ...
                "num_minibatches": {"kind": "fixed", "value": 64},  # ... < 64 minibatches
            }
        },
    }
    with pytest.raises(StudyFailed, match="stage 'near' of 'ppo': all 1 trials failed"):
        run_study(TINY, out=tmp_path, overrides=overrides, progress=False, render=False)
    [trial] = read_results(tmp_path)["algorithms"]["ppo"]["stages"][0]["trials"]
    assert trial["state"] == "FAIL"
    assert trial["fail_reason"].startswith("invalid hyperparameters: ")
    assert "num_minibatches must be <= num_envs * num_steps" in trial["fail_reason"]


def test_parallel_jobs_give_the_numbers_of_one_process(tmp_path: Path) -> None:
    """--jobs 2 with a TPE that leaves its random start after one trial (so slot 1 must wait
    for slot 0) and repeated seeds: the same results as one process, trial for trial."""
    overrides = {
        "curriculum.stages.near.sampler": {"kind": "tpe", "n_startup_trials": 1},
        "curriculum.stages.full.trials": 3,
        "evaluation.repeat_seeds": [11, 12],
    }
    runs = {}
    for jobs in (1, 2):
        out = tmp_path / f"jobs-{jobs}"
        _, runs[jobs] = run_study(
            TINY, out=out, overrides=overrides, progress=False, render=False, jobs=jobs
        )
        assert not list((out / "repeats").glob("*/*.claim"))
    workers = {
        t.user_attrs["worker"]
        for unit in ("ppo:near", "ppo:full", "reinforce:near", "reinforce:full")
        for t in optuna.load_study(
            study_name=f"tiny-study:{unit}",
            storage=f"sqlite:///{tmp_path / 'jobs-2' / 'optuna.db'}",
        ).trials
    }
    # which process ran which trial is the scheduler's choice: on a loaded machine the first
    # may take every slot before the second has imported torch; the numbers agree either way
    assert 1 <= len(workers) <= 2
    # Optuna's trial numbers are ids: a lost race for a slot (a surplus trial) takes one
    drop = ("argv", "number")
    assert differences(deterministic(runs[2], drop=drop), deterministic(runs[1], drop=drop)) == []


def test_per_trial_values_set_each_slot_without_search(tmp_path: Path) -> None:
    overrides = {
        "algorithms": [{"kind": "ppo", "num_envs": 8, "num_steps": 32, "num_minibatches": 2}],
        "curriculum.stages.near.search": {
            "ppo": {"learning_rate": {"kind": "per_trial", "values": [3.0e-4, 7.0e-4]}}
        },
        "curriculum.stages.full.trials": 1,
    }
    _, results = run_study(TINY, out=tmp_path, overrides=overrides, progress=False, render=False)
    trials = results["algorithms"]["ppo"]["stages"][0]["trials"]
    assert [
        t["hyperparameters"]["learning_rate"] for t in sorted(trials, key=lambda t: t["slot"])
    ] == [
        3.0e-4,
        7.0e-4,
    ]
