"""Evaluation scenario sets: the spec section, the plan (layout seeds, --quick), a tiny study
with three scenarios (results per scenario, layout-aware intervals, golden numbers, report) and
``uavspec evaluate --scenario`` reproducing the run's entry exactly."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from study_helpers import TINY, read_results

from uavspec.cli import main
from uavspec.envs.factory import make_vec_env
from uavspec.envs.stages import apply_to_spec, spec_for_stage
from uavspec.errors import SpecError
from uavspec.report import render_report
from uavspec.report.golden import compare, make_golden
from uavspec.spec.loader import load_spec
from uavspec.study import run_study
from uavspec.study.runner import load_plan
from uavspec.study.scenarios import layout_seeds

SCENARIOS = f"""\
extends: {TINY.as_posix()}
name: tiny-scenarios
overrides:
  curriculum.stages.near.search: {{ppo: {{learning_rate: {{kind: log_uniform, low: 1.0e-4, high: 1.0e-3}}}}}}
algorithms:
  - {{kind: ppo, num_envs: 8, num_steps: 32, num_minibatches: 2, update_epochs: 1,
     actor: {{hidden: [16, 16]}}, critic: {{hidden: [16, 16]}}}}
evaluation:
  overrides: {{scenario.obstacles.count: 4, scenario.obstacles.radius: [0.3, 0.5]}}
  repeat_seeds: [11, 12]
  trajectories: 2
  scenarios:
    - {{name: calm, set: final, episodes: 8, layouts: 4}}
    - name: far
      set: final
      episodes: 8
      layouts: 2
      overrides: {{scenario.target.spawn.radius: [16, 18]}}
    - {{name: dev, set: development, episodes: 6}}
"""


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("scenarios") / "scenarios.yaml"
    path.write_text(SCENARIOS)
    return path


@pytest.fixture(scope="module")
def run(spec_file: Path) -> Path:
    out = spec_file.parent / "run"
    run_study(spec_file, out=out, progress=False, render=False)
    return out


def _checkpoint(run: Path) -> Path:
    stage = read_results(run)["algorithms"]["ppo"]["stages"][-1]
    trial = next(t for t in stage["trials"] if t["slot"] == stage["selected_slot"])
    return run / trial["checkpoint"]


# --- spec and plan --------------------------------------------------------------------------


def test_an_evaluation_without_scenarios_is_the_one_scenario_evaluation() -> None:
    plan = load_plan(TINY)
    [scenario] = plan.scenarios
    assert (scenario.name, scenario.set, scenario.episodes) == ("evaluation", "final", 8)
    assert scenario.layouts is None and scenario.description == "tiny-study:full+overrides"
    assert plan.headline is scenario


def test_scenarios_resolve_over_the_evaluation_base(spec_file: Path) -> None:
    plan = load_plan(spec_file)
    assert [s.name for s in plan.scenarios] == ["calm", "far", "dev"]
    assert [s.set for s in plan.scenarios] == ["final", "final", "development"]
    assert plan.headline.name == "calm"
    calm, far = plan.scenario("calm").spec, plan.scenario("far").spec
    assert calm.scenario.obstacles.count == 4 == far.scenario.obstacles.count
    assert far.scenario.target.spawn.radius == (16.0, 18.0)  # type: ignore[union-attr]
    assert calm.scenario.target.spawn.radius == (12.0, 16.0)  # type: ignore[union-attr]


def test_quick_caps_layouts_and_episodes_per_layout(spec_file: Path) -> None:
    overrides = {"evaluation.scenarios.calm.episodes": 60, "evaluation.scenarios.calm.layouts": 6}
    calm = load_plan(spec_file, overrides, quick=True).scenario("calm")
    assert (calm.layouts, calm.episodes) == (4, 20)


@pytest.mark.parametrize(
    ("cell", "message"),
    [
        ("{name: a, episodes: 10, layouts: 3}", "episodes must be a multiple of layouts"),
        ("{name: a, overrides: {scenario.obstacles.cont: 3}}", "did you mean 'count'"),
        ("{name: a, spec: missing.yaml}", "not found"),
    ],
)
def test_bad_scenarios_are_spec_errors_at_their_line(
    spec_file: Path, tmp_path: Path, cell: str, message: str
) -> None:
    bad = tmp_path / "bad.yaml"
    text = SCENARIOS.replace("- {name: dev, set: development, episodes: 6}", f"- {cell}")
    bad.write_text(text)
    line = text.splitlines().index(f"    - {cell}") + 1
    with pytest.raises(SpecError) as error:
        load_spec(bad)
    [problem] = error.value.problems
    assert message in problem.message
    assert (problem.file, problem.line) == (str(bad), line)
    assert problem.key.startswith(("evaluation.scenarios", "scenario.obstacles.cont"))


def test_duplicate_scenario_names_are_refused(spec_file: Path) -> None:
    cells = [{"name": "a"}, {"name": "a"}]
    with pytest.raises(SpecError, match="duplicate scenario name 'a'"):
        load_spec(spec_file, {"evaluation.scenarios": cells})


def test_layout_seeds_depend_on_the_seed_and_the_name_only() -> None:
    seeds = layout_seeds(4, "calm", 5)
    assert seeds == layout_seeds(4, "calm", 5)
    assert seeds[:3] == layout_seeds(4, "calm", 3)  # more layouts keep the first ones
    assert len({layout for layout, _ in seeds}) == 5
    assert layout_seeds(4, "far", 5) != seeds and layout_seeds(5, "calm", 5) != seeds


# --- a study with three scenarios -----------------------------------------------------------


def test_results_hold_every_scenario_with_its_layouts(run: Path) -> None:
    results = read_results(run)
    algo = results["algorithms"]["ppo"]
    assert results["headline_scenario"] == "calm"
    assert list(algo["scenarios"]) == ["calm", "far", "dev"]
    assert algo["evaluation"] == algo["scenarios"]["calm"]["evaluation"]
    assert algo["seed_repeats"] == algo["scenarios"]["calm"]["seed_repeats"]
    seed = 3 + 1  # spec seed + 1
    for name, layouts, method in (("calm", 4, "layout_bootstrap"), ("far", 2, "layout_bootstrap")):
        evaluation = algo["scenarios"][name]["evaluation"]
        assert evaluation["interval_method"] == method and evaluation["seed"] == seed
        kept = evaluation["per_layout"]
        assert [(x["layout_seed"], x["env_seed"]) for x in kept] == [
            tuple(s) for s in layout_seeds(seed, name, layouts)
        ]
        assert [x["episodes"] for x in kept] == [8 // layouts] * layouts
        assert sum(x["successes"] for x in kept) == evaluation["successes"]
        assert sum(evaluation["outcomes"].values()) == 8
    dev = algo["scenarios"]["dev"]["evaluation"]
    assert dev["set"] == "development" and dev["episodes"] == 6
    assert dev["interval_method"] == "wilson" and "per_layout" not in dev
    assert len(algo["scenarios"]["calm"]["evaluation"]["trajectories"]) == 2


def test_seed_repeats_use_the_two_level_bootstrap_with_layouts(run: Path) -> None:
    scenarios = read_results(run)["algorithms"]["ppo"]["scenarios"]
    calm, dev = scenarios["calm"]["seed_repeats"], scenarios["dev"]["seed_repeats"]
    assert calm["seeds"] == [11, 12] and len(calm["evaluations"]) == 2
    assert calm["interval_method"] == "seed_layout_bootstrap" and calm["pooled_interval"] is None
    low, high = calm["interval"]
    assert min(calm["success_rates"]) <= high and low <= max(calm["success_rates"])
    assert dev["interval_method"] == "student_t" and dev["pooled_interval"] is not None
    chain = json.loads((run / "repeats" / "seed-11" / "ppo.evaluation.json").read_text())
    assert list(chain["scenarios"]) == ["calm", "far", "dev"]


def test_golden_numbers_cover_every_scenario(run: Path) -> None:
    results = read_results(run)
    golden = make_golden(results)
    numbers = golden["numbers"]["algorithms"]["ppo"]
    assert set(numbers["scenarios"]) == {"calm", "far", "dev"}
    assert numbers["scenarios"]["far"]["evaluation"]["interval_method"] == "layout_bootstrap"
    assert compare(golden, results) == []
    results["algorithms"]["ppo"]["scenarios"]["far"]["evaluation"]["successes"] += 1
    [difference] = compare(golden, results)
    assert difference.path == "algorithms.ppo.scenarios.far.evaluation.successes"


def test_the_report_shows_every_scenario_and_the_interval_method(run: Path) -> None:
    text = render_report(run).read_text()
    assert "## Evaluation scenarios" in text
    assert "layout_bootstrap" in text and "seed_layout_bootstrap" in text
    assert "percentile bootstrap over layouts (10,000 resamples, seed 0)" in text
    assert text.index("| final") < text.index("| development")


# --- uavspec evaluate -----------------------------------------------------------------------


@pytest.mark.parametrize("name", ["far", "dev"])
def test_evaluate_scenario_reproduces_the_runs_entry(
    run: Path, spec_file: Path, tmp_path: Path, name: str
) -> None:
    out = tmp_path / "record.json"
    args = [str(_checkpoint(run)), str(spec_file), "--scenario", name, "--json", str(out)]
    assert main(["evaluate", *args]) == 0
    record = json.loads(out.read_text())
    expected = read_results(run)["algorithms"]["ppo"]["scenarios"][name]["evaluation"]
    for key in ("trajectories", "obstacles"):
        expected.pop(key, None)
    assert record.pop("checkpoint") == str(_checkpoint(run)) and record.pop("deterministic")
    assert record == expected


def test_evaluate_names_an_unknown_scenario(
    run: Path, spec_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = [str(_checkpoint(run)), str(spec_file), "--scenario", "clam"]
    assert main(["evaluate", *args]) == 2
    assert "no evaluation scenario 'clam'; did you mean 'calm'?" in capsys.readouterr().err


def test_evaluate_applies_set_after_the_stage_overrides(
    run: Path, spec_file: Path, tmp_path: Path
) -> None:
    from uavspec.algos import load_policy
    from uavspec.study.evaluate import evaluate

    checkpoint = _checkpoint(run)
    radius = "scenario.target.spawn.radius=[10, 12]"
    records = []
    for extra in ([], ["--set", radius]):
        out = tmp_path / f"r{len(extra)}.json"
        args = [str(checkpoint), str(spec_file), "--stage", "near", "--episodes", "6"]
        assert main(["evaluate", *args, *extra, "--seed", "9", "--json", str(out)]) == 0
        records.append(json.loads(out.read_text()))
    # the stage's own radius is [3, 5]; --set [10, 12] must win over it
    stage = spec_for_stage(load_spec(spec_file), "near")
    spec = apply_to_spec(stage, {"scenario.target.spawn.radius": [10, 12]}, "test")
    policy = load_policy(checkpoint, seed=9)
    env = make_vec_env(spec, 6, seed=9)
    expected = evaluate(env, lambda obs: policy.act(obs, deterministic=True), 6)
    assert records[1]["returns"] == expected.returns
    assert records[1]["mean_path_length_m"] == expected.mean_path_length_m
    assert records[0]["returns"] != records[1]["returns"]


def test_the_run_summary_lists_every_scenario(
    run: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from uavspec.study.progress import print_summary

    monkeypatch.setenv("COLUMNS", "200")  # rich cuts tables to 80 columns without a terminal
    print_summary(read_results(run), str(run))
    printed = capsys.readouterr().out
    for name in ("calm", "far", "dev", "development", "2 seeds"):
        assert name in printed


def test_results_of_one_scenario_read_as_scenario_evaluation(run: Path) -> None:
    from uavspec.report.scenario_tables import scenario_results, scenario_table

    results = read_results(run)
    algo = results["algorithms"]["ppo"]
    old = {k: v for k, v in algo.items() if k != "scenarios"}  # results.json before sets
    [(name, entry)] = scenario_results(old).items()
    assert name == "evaluation" and entry["evaluation"] == algo["evaluation"]
    assert scenario_table({"algorithms": {"ppo": old}}) is None
    table = scenario_table(results)
    assert table is not None
    assert [row[1] for row in table.rows] == ["calm", "calm", "far", "far", "dev", "dev"]
