"""The committed quadrotor-study policies (reports/sujecki2026/checkpoints/) load in
`uavspec evaluate` and give, on the unseen scenario with the study's evaluation seed, exactly
the numbers of the committed results.json; the PPO policy meets the issue's 90 % target."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from uavspec.cli import main
from uavspec.study.plan import EVALUATION_SEED_OFFSET

REPORT = Path("reports/sujecki2026")
UNSEEN = "specs/sujecki2026/test_unseen.yaml"
KEYS = ("episodes", "successes", "outcomes", "mean_return", "mean_length", "success_interval")


@pytest.mark.parametrize("label", ["ppo", "reinforce"])
def test_committed_policy_reproduces_the_reports_evaluation(label: str, tmp_path: Path) -> None:
    results = json.loads((REPORT / "results.json").read_text())
    theirs = results["algorithms"][label]["evaluation"]
    seed = results["spec"]["seed"] + EVALUATION_SEED_OFFSET
    out = tmp_path / "evaluation.json"
    checkpoint = REPORT / "checkpoints" / f"{label}.pt"
    args = [str(checkpoint), UNSEEN, "--episodes", str(theirs["episodes"]), "--seed", str(seed)]
    assert main(["evaluate", *args, "--json", str(out)]) == 0
    mine = json.loads(out.read_text())
    assert {k: mine[k] for k in KEYS} == {k: theirs[k] for k in KEYS}
    if label == "ppo":
        assert mine["success_rate"] >= 0.9
