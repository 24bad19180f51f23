"""What ``uavspec run`` prints without a terminal: full-width plain summary tables, the run
folder with ``--no-progress`` and nothing at all with ``--quiet``."""

from __future__ import annotations

from pathlib import Path

import pytest
from study_helpers import TINY, run_cli

LABEL = "ppo_with_a_label_longer_than_any_column"
STAGE = "narrow_gap_stage_with_a_long_name"
ARGS = (
    "--no-report",
    "--set",
    f"algorithms=[{{kind: ppo, name: {LABEL}, num_envs: 8, num_steps: 32, num_minibatches: 2,"
    " update_epochs: 1, actor: {hidden: [8]}, critic: {hidden: [8]}}]",
    "--set",
    f"curriculum.stages.0.name={STAGE}",
    "--set",
    f"curriculum.stages.0.search={{{LABEL}: {{learning_rate: {{kind: fixed, value: 0.001}}}}}}",
    "--set",
    "curriculum.stages.1.search={}",
    "--set",
    "curriculum.stages.0.trials=1",
    "--set",
    "curriculum.stages.1.trials=1",
    "--set",
    "evaluation.episodes=4",
)


@pytest.fixture(scope="module")
def first(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """A finished tiny run, its stdout captured through a pipe (not a terminal)."""
    out = tmp_path_factory.mktemp("output") / "run"
    done = run_cli("run", str(TINY), "--out", str(out), *ARGS)
    assert done.returncode == 0, done.stderr
    return out, done.stdout


def test_piped_summary_tables_are_not_cut(first: tuple[Path, str]) -> None:
    out, stdout = first
    assert LABEL in stdout and STAGE in stdout
    assert "..." not in stdout and "…" not in stdout
    assert "eval/episodic_return" in stdout
    assert "\x1b[" not in stdout  # plain text: no colour or cursor codes
    rows = [line for line in stdout.splitlines() if LABEL in line]
    assert len(rows) == 3  # two stages and the final evaluation
    assert stdout.rstrip().endswith(f"run folder: {out}  (tensorboard --logdir {out}/tb)")


def test_no_progress_still_prints_where_the_results_are(first: tuple[Path, str]) -> None:
    out, _ = first
    done = run_cli("run", str(TINY), "--out", str(out), "--no-progress", *ARGS)
    assert done.returncode == 0, done.stderr
    assert f"run folder: {out}" in done.stdout
    assert LABEL in done.stdout


def test_quiet_prints_nothing_on_success(first: tuple[Path, str]) -> None:
    out, _ = first
    done = run_cli("run", str(TINY), "--out", str(out), "--quiet", *ARGS)
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "")
    assert (out / "results.json").is_file()
