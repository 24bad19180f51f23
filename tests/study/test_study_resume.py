"""Resume: a `uavspec run` killed with SIGKILL in the middle of a stage, then started again,
finishes every planned trial, runs none twice after it finished, and gives the numbers of an
uninterrupted run (Optuna's trial numbers aside: the killed attempt took one)."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import optuna
from optuna.trial import TrialState
from study_helpers import TINY, cli, cli_env, deterministic, read_results, run_cli

ARGS = ("--no-progress", "--no-report")


def _kill_during_second_trial(out: Path) -> None:
    """Start the study and SIGKILL it once slot 0 of stage 1 (PPO) finished and slot 1 runs."""
    finished = out / "tb" / "near" / "ppo" / "slot-0" / "checkpoint.pt"
    running = out / "tb" / "near" / "ppo" / ".attempts" / "trial-1" / "metrics.jsonl"
    process = subprocess.Popen(
        cli("run", str(TINY), "--out", str(out), *ARGS),
        env=cli_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 240
    try:
        while not (finished.is_file() and running.is_file()):
            assert process.poll() is None, process.stderr.read() if process.stderr else ""
            assert time.monotonic() < deadline, "the study never reached its second trial"
            time.sleep(0.01)
    finally:
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=30)


def test_killed_run_resumes_to_the_uninterrupted_result(tmp_path: Path) -> None:
    killed, clean = tmp_path / "killed", tmp_path / "clean"
    _kill_during_second_trial(killed)
    storage = f"sqlite:///{killed / 'optuna.db'}"
    study = optuna.load_study(study_name="tiny-study:ppo:near", storage=storage)
    assert [t.state for t in study.get_trials()] == [TrialState.COMPLETE, TrialState.RUNNING]
    assert not (killed / "results.json").exists()

    resumed = run_cli("run", str(TINY), "--out", str(killed), *ARGS)
    assert resumed.returncode == 0, resumed.stderr
    trials = optuna.load_study(study_name="tiny-study:ppo:near", storage=storage).get_trials()
    assert [(t.number, t.state, t.user_attrs["slot"]) for t in trials] == [
        (0, TrialState.COMPLETE, 0),
        (1, TrialState.FAIL, 1),
        (2, TrialState.COMPLETE, 1),
    ]
    assert trials[1].user_attrs["fail_reason"] == "interrupted"
    assert trials[2].params == trials[1].params
    assert trials[2].user_attrs["seed"] == trials[1].user_attrs["seed"]
    assert not (killed / "tb" / "near" / "ppo" / ".attempts").exists()

    uninterrupted = run_cli("run", str(TINY), "--out", str(clean), *ARGS)
    assert uninterrupted.returncode == 0, uninterrupted.stderr
    a = deterministic(read_results(killed), drop=("number",))
    b = deterministic(read_results(clean), drop=("number",))
    assert a == b


def test_ctrl_c_stops_cleanly(tmp_path: Path) -> None:
    running = tmp_path / "tb" / "near" / "ppo" / ".attempts" / "trial-0" / "metrics.jsonl"
    process = subprocess.Popen(
        cli("run", str(TINY), "--out", str(tmp_path), *ARGS),
        env=cli_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        # a shell's background job ignores SIGINT, and so would the child: restore it
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 240
    while not running.is_file():
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.01)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    study = optuna.load_study(
        study_name="tiny-study:ppo:near", storage=f"sqlite:///{tmp_path / 'optuna.db'}"
    )
    [trial] = study.get_trials()
    assert trial.state == TrialState.FAIL and trial.user_attrs["fail_reason"] == "interrupted"
