"""The report's Scenarios section: the world in words and one image per stage and scenario."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image
from report_fixture_run import fake_run  # noqa: F401  (fixture)

from uavspec.report.render import render_report
from uavspec.report.scenarios import IMAGE_SIZE, scenario_section
from uavspec.spec.loader import load_spec

SPEC = """\
name: shown
seed: 4
scenario:
  world: {shape: box, x: [-15, 15], y: [-15, 15], ceiling: 12}
  obstacles: {count: [2, 4], radius: [0.4, 0.6], height: [4, 8], min_spacing: 1.0, keep_out: 2}
  target: {spawn: {kind: uniform_box, low: [6, -4, 2], high: [10, 4, 4]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 3.0}
      spawn: {kind: fixed, position: [-8, 0, 3]}
sensors:
  - {kind: target_relative}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
termination: {max_steps: 20}
algorithms:
  - {kind: ppo, total_timesteps: 64}
curriculum:
  stages:
    - {name: open, overrides: {scenario.obstacles.count: 0}}
    - {name: trees}
evaluation:
  episodes: 6
  scenarios:
    - {name: shifted, layouts: 3, overrides: {scenario.obstacles.count: 8}}
"""


def _manifest(run: Path) -> None:
    spec_file = run / "shown.yaml"
    spec_file.write_text(SPEC)
    dump = load_spec(spec_file).model_dump(mode="json")
    manifest = {"spec_file": str(spec_file), "quick": False, "spec": dump}
    (run / "manifest.json").write_text(json.dumps(manifest))


def test_the_report_shows_every_stage_and_scenario(fake_run: Path) -> None:  # noqa: F811
    _manifest(fake_run)
    text = render_report(fake_run).read_text()
    section = text[text.index("## Scenarios") : text.index("## Stage 1")]
    assert "- world: box x -15 to 15 m, y -15 to 15 m (30 x 30 m)" in section
    assert "### stage open\n\n- `obstacles.count: 2-4 -> 0`" in section
    assert "### stage trees\n\n- no changes" in section
    heading = "### scenario shifted (6 episodes, 3 fixed layouts of 2 episodes, final set, seed 5)"
    assert heading + "\n\n- `obstacles.count: 2-4 -> 8`" in section
    assert "- `obstacles.count: 2-4 -> 8`" in section
    plots = fake_run / "report" / "plots" / "scenarios"
    names = sorted(p.name for p in plots.glob("*.png"))
    assert names == ["scenario_shifted.png", "stage_open.png", "stage_trees.png"]
    for name in names:
        assert f"(plots/scenarios/{name})" in section
    images = {n: np.asarray(Image.open(plots / n).convert("RGB")) for n in names}
    assert images["stage_open.png"].shape == (IMAGE_SIZE[1], IMAGE_SIZE[0], 3)
    trunk = 0.8 * np.array([0x6B, 0x8E, 0x23]) + 0.2 * 255  # obstacle face at alpha 0.8 on white
    green = {
        n: int((np.abs(im.astype(int) - trunk).sum(axis=2) < 60).sum()) for n, im in images.items()
    }
    assert green["stage_open.png"] == 0 < green["stage_trees.png"] < green["scenario_shifted.png"]


def test_without_a_readable_spec_the_section_says_so(tmp_path: Path) -> None:
    assert scenario_section(tmp_path, tmp_path / "report") == []  # no manifest: no section
    (tmp_path / "manifest.json").write_text(json.dumps({"spec_file": "x.yaml"}))
    lines = scenario_section(tmp_path, tmp_path / "report")
    assert lines[0] == "## Scenarios" and lines[2].startswith("The run's spec could not be read")
