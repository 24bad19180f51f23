"""Tiny seeded studies compared with committed golden files through `uavspec verify`.

The golden files are written by `uavspec golden` from a real run (see README.md here); a test
that changes a reward weight checks that verify then fails.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from uavspec.cli import main

HERE = Path(__file__).parent
SPEC = HERE / "specs" / "tiny_point_mass.yaml"
GOLDEN = HERE / "golden_tiny.yaml"
QUADROTOR_SPEC = HERE / "specs" / "sujecki2026_reduced.yaml"
QUADROTOR_GOLDEN = HERE / "golden_sujecki2026_reduced.yaml"


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The tiny study, run once for the module."""
    out = tmp_path_factory.mktemp("golden") / "run"
    assert main(["run", str(SPEC), "--out", str(out), "--no-progress"]) == 0
    return out


def _require_golden() -> None:
    if not GOLDEN.is_file():
        pytest.fail(
            f"{GOLDEN.name} is missing: generate it as tests/golden/README.md says "
            "(uavspec run ... && uavspec golden ...)"
        )


def test_tiny_study_matches_its_golden_file(tiny_run: Path) -> None:
    _require_golden()
    assert main(["verify", str(tiny_run), "--golden", str(GOLDEN)]) == 0


def test_a_changed_reward_weight_fails_verify(
    tiny_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    _require_golden()
    out = tmp_path / "run"
    weight = "--set=rewards.terms.time_penalty.weight=0.2"  # the spec says 0.01
    assert main(["run", str(SPEC), "--out", str(out), "--no-progress", "--no-report", weight]) == 0
    capsys.readouterr()
    assert main(["verify", str(out), "--golden", str(GOLDEN)]) == 1
    printed = capsys.readouterr().out
    assert "difference(s) beyond rtol" in printed
    assert "evaluation.mean_return" in printed  # the weight enters every return


def test_golden_file_regenerates_identically(tiny_run: Path, tmp_path: Path) -> None:
    """`uavspec golden` on a fresh run writes the committed numbers again."""
    _require_golden()
    from uavspec.report.golden import load_golden

    fresh = tmp_path / "fresh.yaml"
    assert main(["golden", str(tiny_run), "--out", str(fresh)]) == 0
    assert load_golden(fresh)["numbers"] == load_golden(GOLDEN)["numbers"]


def test_evaluate_command_reproduces_the_runs_evaluation(tiny_run: Path, tmp_path: Path) -> None:
    """`uavspec evaluate` on the selected last-stage checkpoint, with the runner's evaluation
    seed (spec seed + EVALUATION_SEED_OFFSET) and env count, gives the same numbers."""
    from uavspec.study.plan import EVALUATION_SEED_OFFSET

    results = json.loads((tiny_run / "results.json").read_text())
    far = results["algorithms"]["ppo"]["stages"][-1]
    checkpoint = next(t for t in far["trials"] if t["slot"] == far["selected_slot"])["checkpoint"]
    seed = results["spec"]["seed"] + EVALUATION_SEED_OFFSET
    out = tmp_path / "evaluation.json"
    args = [str(tiny_run / checkpoint), str(SPEC), "--stage", far["name"], "--episodes", "10"]
    args += ["--num-envs", "5", "--seed", str(seed), "--json", str(out)]
    assert main(["evaluate", *args]) == 0
    mine = json.loads(out.read_text())
    theirs = results["algorithms"]["ppo"]["evaluation"]
    keys = ["episodes", "successes", "outcomes", "mean_return", "mean_length"]
    keys += ["mean_path_length_m", "mean_action_change", "success_interval"]
    assert {k: mine[k] for k in keys} == {k: theirs[k] for k in keys}


def test_reduced_quadrotor_study_matches_its_golden_file(tmp_path: Path) -> None:
    """The quadrotor study's whole pipeline at a reduced budget, run with two local jobs,
    against the golden file written from a one-process run."""
    if not QUADROTOR_GOLDEN.is_file():
        pytest.fail(f"{QUADROTOR_GOLDEN.name} is missing: generate it as README.md here says")
    out = tmp_path / "run"
    args = ["run", str(QUADROTOR_SPEC), "--out", str(out), "--no-progress", "--no-report"]
    assert main([*args, "--jobs", "2"]) == 0
    assert main(["verify", str(out), "--golden", str(QUADROTOR_GOLDEN)]) == 0


CHEN_SPEC = HERE / "specs" / "chen2024_reduced.yaml"
CHEN_GOLDEN = HERE / "golden_chen2024_reduced.yaml"


def test_reduced_attacker_defender_study_matches_its_golden_file(tmp_path: Path) -> None:
    """The attacker/defender study (both drones' SAC v1 in the same games, the two test starts
    with sampled actions) at a reduced budget, against its golden file."""
    if not CHEN_GOLDEN.is_file():
        pytest.fail(f"{CHEN_GOLDEN.name} is missing: generate it as README.md here says")
    out = tmp_path / "run"
    args = ["run", str(CHEN_SPEC), "--out", str(out), "--no-progress", "--no-report"]
    assert main(args) == 0
    assert main(["verify", str(out), "--golden", str(CHEN_GOLDEN)]) == 0


RECON_SPEC = HERE / "specs" / "kallstrom2020_recon_reduced.yaml"
RECON_GOLDEN = HERE / "golden_kallstrom2020_recon_reduced.yaml"


def test_reduced_reconnaissance_study_matches_its_golden_file(tmp_path: Path) -> None:
    """Fixed-wing aircraft, points of interest, a parameter schedule over the area's radius,
    MADDPG and independent DDPG, tested at three radii: at a reduced budget, two local jobs,
    against a golden file written by one process."""
    if not RECON_GOLDEN.is_file():
        pytest.fail(f"{RECON_GOLDEN.name} is missing: generate it as README.md here says")
    out = tmp_path / "run"
    args = ["run", str(RECON_SPEC), "--out", str(out), "--no-progress", "--no-report"]
    assert main([*args, "--jobs", "2"]) == 0
    assert main(["verify", str(out), "--golden", str(RECON_GOLDEN)]) == 0


AIRSTRIKE_SPEC = HERE / "specs" / "kallstrom2020_airstrike_reduced.yaml"
AIRSTRIKE_GOLDEN = HERE / "golden_kallstrom2020_airstrike_reduced.yaml"


def test_reduced_airstrike_study_matches_its_golden_file(tmp_path: Path) -> None:
    """Tuple actions (a goal x a speed) with Gumbel-softmax goal heads, a preference theta
    shared per game, MADDPG and independent DDPG, tested at three thetas with each objective's
    sum per game: at a reduced budget, two local jobs, against a golden file written by one
    process."""
    if not AIRSTRIKE_GOLDEN.is_file():
        pytest.fail(f"{AIRSTRIKE_GOLDEN.name} is missing: generate it as README.md here says")
    out = tmp_path / "run"
    args = ["run", str(AIRSTRIKE_SPEC), "--out", str(out), "--no-progress", "--no-report"]
    assert main([*args, "--jobs", "2"]) == 0
    assert main(["verify", str(out), "--golden", str(AIRSTRIKE_GOLDEN)]) == 0


SONG_SPEC = Path("specs") / "song2023" / "pbdb.yaml"
SONG_GOLDEN = HERE / "golden_song2023_quick.yaml"


def test_quick_self_play_study_matches_its_golden_file(tmp_path: Path) -> None:
    """The air-sea self-play study's main variant with --quick: behaviour cloning from a rule,
    clip2-PPO rounds against a PB-n + DB-n pool, the archive, the panel test."""
    if not SONG_GOLDEN.is_file():
        pytest.fail(f"{SONG_GOLDEN.name} is missing: generate it as README.md here says")
    out = tmp_path / "run"
    assert main(["run", str(SONG_SPEC), "--quick", "--out", str(out), "--no-progress"]) == 0
    assert main(["verify", str(out), "--golden", str(SONG_GOLDEN)]) == 0
