"""The rendered report: files, PNGs, every table in report.md, paper values, the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from report_fixture_run import fake_run  # noqa: F401  (fixture)

from uavspec.cli import main
from uavspec.report.plots import (
    learning_curves_figure,
    plot_learning_curves,
    plot_outcomes,
    plot_trajectories,
)
from uavspec.report.render import render_report
from uavspec.report.results import load_results


def _non_blank_png(path: Path) -> None:
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pixels = np.asarray(Image.open(path).convert("L"))
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100
    assert (pixels < 200).mean() > 0.01  # something was drawn


def test_plots_are_non_empty_pngs(fake_run: Path, tmp_path: Path) -> None:  # noqa: F811
    results = load_results(fake_run)
    _non_blank_png(plot_learning_curves(fake_run, results, "trees", tmp_path / "c.png"))
    _non_blank_png(plot_outcomes(results, tmp_path / "o.png"))
    evaluation = results["algorithms"]["ppo"]["evaluation"]
    _non_blank_png(plot_trajectories(evaluation, "ppo", tmp_path / "t.png"))
    _non_blank_png(plot_trajectories({}, "empty", tmp_path / "e.png"))


def test_learning_curves_show_the_success_rate_window_and_carried_point(
    fake_run: Path,  # noqa: F811
) -> None:
    """A success-rate axis per algorithm: every evaluation marked, the last select.last_k
    (2) filled and shaded for the selected trial, the carried step-0 point in stage 2 only."""
    results = load_results(fake_run)
    for stage, carried in (("open_field", False), ("trees", True)):
        figure = learning_curves_figure(fake_run, results, stage)
        success = [ax for ax in figure.axes if ax.get_ylabel() == "success rate"]
        assert len(success) == 2  # ppo, reinforce
        ax = success[0]
        assert "window: last 2" in ax.get_title()
        trials = results["algorithms"]["ppo"]["stages"][0]["trials"]
        joined = [line for line in ax.lines if line.get_marker() == "o" and line.get_ls() == "-"]
        assert len(joined) == len(trials)
        steps = [e["step"] for e in trials[0]["evaluations"]]
        assert list(joined[0].get_xdata()) == steps
        labels = [line.get_label() for line in ax.lines]
        assert "last 2 (selection window)" in labels
        assert ("carried (step 0)" in labels) is carried
        assert len(ax.patches) == 1  # the selected trial's window, shaded
        low, high = ax.patches[0].get_x(), ax.patches[0].get_x() + ax.patches[0].get_width()
        assert low < steps[-2] < steps[-1] < high and steps[-3] < low


def test_plots_leave_no_pyplot_figures(fake_run: Path, tmp_path: Path) -> None:  # noqa: F811
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    plot_outcomes(load_results(fake_run), tmp_path / "o.png")
    assert plt.get_fignums() == before


def test_render_writes_every_table_and_plot(fake_run: Path) -> None:  # noqa: F811
    report = render_report(fake_run)
    assert report == fake_run / "report" / "report.md"
    tables = sorted(p.stem for p in (report.parent / "tables").glob("*.csv"))
    assert tables == sorted(p.stem for p in (report.parent / "tables").glob("*.tex"))
    # 2 stages x (2 algos x 2 + comparison) + stage 2's transfer + evaluation + seeds, then
    # the appendix: every resolved hyperparameter, 2 stages x 2 algos
    assert len(tables) == 17
    assert "s2_trees_transfer" in tables and "s1_open-field_transfer" not in tables
    assert "s1_open-field_ppo_hyperparameters_all" in tables
    text = report.read_text()
    for stem in tables:
        assert f"(tables/{stem}.csv)" in text
    plots = sorted(p.name for p in (report.parent / "plots").glob("*.png"))
    assert plots == [
        "curves_s1_open-field.png",
        "curves_s2_trees.png",
        "outcomes.png",
        "trajectories_ppo.png",
        "trajectories_reinforce.png",
    ]
    for name in plots:
        assert f"(plots/{name})" in text
        _non_blank_png(report.parent / "plots" / name)
    results = json.loads((fake_run / "results.json").read_text())
    lr = results["algorithms"]["ppo"]["stages"][0]["trials"][0]["params"]["learning_rate"]
    assert f"| learning_rate \\* | {lr:.5g} |" in text
    assert "## Paper reference" not in text


def test_paper_values_from_report_extra(fake_run: Path, tmp_path: Path) -> None:  # noqa: F811
    extra = {"paper": {"evaluation": {"ppo": {"success_rate": 0.71}}}}
    (fake_run / "report_extra.json").write_text(json.dumps(extra))
    report = render_report(fake_run, tmp_path / "out")
    text = report.read_text()
    assert "## Paper reference" in text
    assert "| ppo | evaluation: success\\_rate | 0.71 | 0.7 | -0.01 |" not in text  # no _ escape
    assert "| ppo | evaluation: success_rate | 0.71 | 0.7 | -0.01 |" in text
    assert (tmp_path / "out" / "tables" / "paper.csv").is_file()


def test_paper_values_from_manifest(fake_run: Path) -> None:  # noqa: F811
    manifest = {"spec": {"report": {"paper": {"evaluation": {"reinforce": {"successes": 10}}}}}}
    (fake_run / "manifest.json").write_text(json.dumps(manifest))
    text = render_report(fake_run).read_text()
    assert "| reinforce | evaluation: successes | 10 | 7 | -3 |" in text


def test_report_command(fake_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:  # noqa: F811
    assert main(["report", str(fake_run), "--out", str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / "report.md").is_file()
    assert "wrote" in capsys.readouterr().out
    assert main(["report", str(tmp_path / "missing")]) == 2
    assert "results.json does not exist" in capsys.readouterr().err


def test_title_from_manifest_and_extra_overrides(fake_run: Path) -> None:  # noqa: F811
    manifest = {"spec": {"report": {"title": "Quadrotor study", "paper": {"source": "x"}}}}
    (fake_run / "manifest.json").write_text(json.dumps(manifest))
    extra = {"paper": {"evaluation": {"ppo": {"successes": 71}}}}
    (fake_run / "report_extra.json").write_text(json.dumps(extra))
    text = render_report(fake_run).read_text()
    assert text.startswith("# Quadrotor study\n")
    assert "| ppo | evaluation: successes | 71 | 7 | -64 |" in text
