"""Distributed: two `uavspec worker` processes share the quickstart study (PPO and REINFORCE,
``specs/quickstart.yaml``, reduced with --quick: 8 trials of 1-2 s) through
PostgreSQL, then `uavspec run` finishes it. Needs UAVSPEC_TEST_POSTGRES_URL (``.ci/run``
starts a server on loopback and sets it)."""

from __future__ import annotations

import os
import subprocess
import uuid
from pathlib import Path

import optuna
import pytest
from optuna.trial import TrialState
from study_helpers import cli, cli_env, read_results, run_cli

from uavspec.study.storage import open_storage

ROOT = Path(__file__).resolve().parents[2]
QUICKSTART = ROOT / "specs" / "quickstart.yaml"
URL = os.environ.get("UAVSPEC_TEST_POSTGRES_URL")


def _start_workers(spec: Path, args: tuple[str, ...], count: int = 2) -> list[subprocess.Popen]:
    """``count`` ``uavspec worker`` processes on ``spec`` with ``args``."""
    return [
        subprocess.Popen(
            cli("worker", str(spec), *args),
            env=cli_env(),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for _ in range(count)
    ]


pytestmark = [
    pytest.mark.postgres,
    pytest.mark.skipif(not URL, reason="UAVSPEC_TEST_POSTGRES_URL is not set (see .ci/run)"),
]


def test_two_workers_share_the_study(tmp_path: Path) -> None:
    assert URL is not None
    name = f"pg-quickstart-{uuid.uuid4().hex[:8]}"  # a fresh study in a shared database
    args = ("--quick", "--out", str(tmp_path), "--storage", URL, "--set", f"name={name}")
    args += ("--no-progress", "--poll", "0.5")
    workers = _start_workers(QUICKSTART, args)
    storage = open_storage(URL, heartbeat=False)
    try:
        for worker in workers:
            _, stderr = worker.communicate(timeout=300)
            assert worker.returncode == 0, stderr
        final = run_cli("run", str(QUICKSTART), *args, "--no-report")
        assert final.returncode == 0, final.stderr

        results = read_results(tmp_path)
        ran_by: set[str] = set()
        for label in ("ppo", "reinforce"):
            for stage in results["algorithms"][label]["stages"]:
                assert stage["planned_trials"] == 2
                assert [t["slot"] for t in stage["trials"]] == [0, 1]
                assert {t["state"] for t in stage["trials"]} == {"COMPLETE"}
                study = optuna.load_study(study_name=stage["study_name"], storage=storage)
                finished = [t for t in study.get_trials() if t.state == TrialState.COMPLETE]
                assert sorted(t.user_attrs["slot"] for t in finished) == [0, 1]  # none twice
                ran_by |= {t.user_attrs["worker"].rsplit(":", 1)[1] for t in finished}
            assert results["algorithms"][label]["evaluation"]["episodes"] == 20
        # both workers ran trials; the final `uavspec run` found nothing left to do
        assert ran_by == {str(w.pid) for w in workers}
    finally:
        for worker in workers:
            if worker.poll() is None:
                worker.kill()
        for summary in optuna.get_all_study_summaries(storage):
            if summary.study_name.startswith(f"{name}:"):
                optuna.delete_study(study_name=summary.study_name, storage=storage)


RECON = ROOT / "tests" / "golden" / "specs" / "kallstrom2020_recon_reduced.yaml"


def test_workers_share_a_game_study_and_its_seed_chains(tmp_path: Path) -> None:
    """How the reconnaissance study runs at full scale: one PostgreSQL study of a spec with
    `evaluation.repeat_seeds`; every worker takes trials, then the seeds' chains."""
    assert URL is not None
    name = f"pg-recon-{uuid.uuid4().hex[:8]}"
    args = ("--out", str(tmp_path), "--storage", URL, "--set", f"name={name}",
            "--set", "evaluation.repeat_seeds=[1, 2]", "--no-progress", "--poll", "0.5")  # fmt: skip
    workers = _start_workers(RECON, args)
    storage = open_storage(URL, heartbeat=False)
    try:
        for worker in workers:
            _, stderr = worker.communicate(timeout=300)
            assert worker.returncode == 0, stderr
        # every chain is finished: the final `uavspec run` only gathers the results
        for seed in (1, 2):
            assert (tmp_path / "repeats" / f"seed-{seed}" / "maddpg.evaluation.json").is_file()
        final = run_cli("run", str(RECON), *args, "--no-report")
        assert final.returncode == 0, final.stderr
        algorithm = read_results(tmp_path)["algorithms"]["maddpg"]
        (stage,) = algorithm["stages"]
        assert [t["state"] for t in stage["trials"]] == ["COMPLETE"]
        study = optuna.load_study(study_name=stage["study_name"], storage=storage)
        # the slot completed once; on a starved machine a worker's trial may miss its
        # heartbeats, be failed as stale and run again (the README's recovery), never twice
        states = [t.state for t in study.get_trials()]
        assert states.count(TrialState.COMPLETE) == 1
        assert set(states) <= {TrialState.COMPLETE, TrialState.FAIL}
        for scenario in ("r5km", "r10km", "r20km"):
            repeats = algorithm["scenarios"][scenario]["seed_repeats"]
            assert repeats["seeds"] == [1, 2]
            assert [e["episodes"] for e in repeats["evaluations"]] == [10, 10]
    finally:
        for worker in workers:
            if worker.poll() is None:
                worker.kill()
        for summary in optuna.get_all_study_summaries(storage):
            if summary.study_name.startswith(f"{name}:"):
                optuna.delete_study(study_name=summary.study_name, storage=storage)


def test_two_workers_share_a_fleet_studys_seeds(tmp_path: Path) -> None:
    """A fleet self-play study's seeds are its work units: two workers run the four between them."""
    assert URL is not None
    name = f"pg-fleet-{uuid.uuid4().hex[:8]}"
    spec = ROOT / "specs" / "song2023" / "pbdb.yaml"
    args = ("--quick", "--out", str(tmp_path), "--storage", URL, "--set", f"name={name}")
    args += ("--set", "seeds=[0, 1, 2, 3]", "--poll", "0.5", "-q")
    workers = _start_workers(spec, args)
    storage = open_storage(URL, heartbeat=False)
    try:
        for worker in workers:
            _, stderr = worker.communicate(timeout=600)
            assert worker.returncode == 0, stderr
        final = run_cli("run", str(spec), *args)
        assert final.returncode == 0, final.stderr
        results = read_results(tmp_path)
        assert sorted(results["runs"]) == [f"seed-{s}" for s in range(4)]
        (summary,) = [
            s
            for s in optuna.get_all_study_summaries(storage)
            if s.study_name.startswith(f"fleet:{name}:")
        ]
        study = optuna.load_study(study_name=summary.study_name, storage=storage)
        finished = [t for t in study.get_trials() if t.state == TrialState.COMPLETE]
        assert sorted(t.user_attrs["slot"] for t in finished) == [0, 1, 2, 3]  # none twice
        assert {t.user_attrs["worker"].rsplit(":", 1)[1] for t in finished} == {
            str(w.pid) for w in workers
        }
    finally:
        for worker in workers:
            if worker.poll() is None:
                worker.kill()
        for summary in optuna.get_all_study_summaries(storage):
            if summary.study_name.startswith(f"fleet:{name}:"):
                optuna.delete_study(study_name=summary.study_name, storage=storage)
