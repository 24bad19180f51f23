"""The committed quadrotor-study evidence (reports/sujecki2026/) is what its policies do.

The committed policies load in `uavspec evaluate` and reproduce, cell for cell, the numbers of
the committed results.json (`--scenario` reruns one cell exactly as the run did); the PPO policy
meets the issue's 90 % target in the in-distribution cell, and the noise-randomised one keeps
90 % with ray noise at 5 % of the range; every table of the README has its JSON beside it.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from uavspec.cli import main

REPORT = Path("reports/sujecki2026")
STUDY = "specs/sujecki2026/study.yaml"
UNSEEN = "specs/sujecki2026/test_unseen.yaml"
KEYS = ("episodes", "successes", "outcomes", "mean_return", "mean_length", "success_interval")


def _results() -> dict:
    return json.loads((REPORT / "results.json").read_text())


@pytest.mark.parametrize(("label", "cell"), [("ppo", "in_distribution"), ("reinforce", "mirrored")])
def test_committed_policy_reproduces_a_cell_of_the_results(
    label: str, cell: str, tmp_path: Path
) -> None:
    theirs = _results()["algorithms"][label]["scenarios"][cell]["evaluation"]
    out = tmp_path / "evaluation.json"
    checkpoint = REPORT / "checkpoints" / f"{label}.pt"
    args = [str(checkpoint), STUDY, "--scenario", cell, "--json", str(out)]
    assert main(["evaluate", *args]) == 0
    mine = json.loads(out.read_text())
    assert {k: mine[k] for k in KEYS} == {k: theirs[k] for k in KEYS}
    if label == "ppo":
        assert mine["success_rate"] >= 0.9


def test_the_noise_randomised_policy_keeps_90_percent_at_5_percent_ray_noise(
    tmp_path: Path,
) -> None:
    out = tmp_path / "evaluation.json"
    checkpoint = REPORT / "checkpoints" / "ppo_noise_dr.pt"
    args = [str(checkpoint), UNSEEN, "--set", "sensors.0.noise_std=0.05", "--json", str(out)]
    assert main(["evaluate", *args]) == 0
    assert json.loads(out.read_text())["success_rate"] >= 0.9


def test_every_table_has_its_evidence_committed() -> None:
    readme = (REPORT / "README.md").read_text()
    assert (REPORT / "manifest.json").is_file()
    for section, evidence in (
        ("## Ray noise", "noise.json"),
        ("at PPO's budget", "equal_budget/results.json"),
        ("## The paper's sensing exactly", "paper_sensing/results.json"),
        ("## The paper's own settings", "replay/results.json"),
        ("## Observation ablation", "ablation/full.json"),
    ):
        if section in readme:
            assert (REPORT / evidence).is_file(), f"{section!r} without {evidence}"
    noise = json.loads((REPORT / "noise.json").read_text())
    assert {r["checkpoint"] for r in noise["rows"]} == {"ppo", "ppo_noise_dr"}
