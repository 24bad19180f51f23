"""Assemble ``reports/sujecki2026/`` from finished runs of the quadrotor study, then write its
README from the committed files alone.

Collect (unless ``--render-only``), from the runs given:

- ``report.md``, ``plots/``, ``tables/``: ``uavspec report`` of the study run (Tables 2-17,
  Figures 5-7, the evaluation scenarios and trajectories);
- ``results.json``, ``manifest.json``: the study run's own files;
- ``checkpoints/<algorithm>.pt``: each algorithm's selected last-stage policy, and
  ``checkpoints/ppo_noise_dr.pt`` from the noise-randomised run;
- ``noise_dr/``, ``equal_budget/``, ``paper_sensing/``: each variant's results.json (without
  trajectories) and manifest.json; ``equal_budget/gradients.json``: the gradient statistics and
  return curve of REINFORCE's selected trials, read from their metrics.jsonl;
- ``replay/``: the rendered report and results.json of the run of ``replay.yaml``.

Render: ``README.md``, the comparison with the paper, from those files plus ``noise.json``
(``runners/sujecki2026_noise.py``) and ``ablation.md`` (``runners/sujecki2026_ablation.py``)
when they are there. Its explanations are text; every number of ours in it is read from the
files in ``--out``, every number of the paper from the spec's ``report.paper`` or the paper's
tables as quoted.

Usage: python runners/sujecki2026_report.py [--run runs/sujecki2026]
       [--noise-dr runs/sujecki2026-noise-dr] [--equal-budget runs/sujecki2026-equal-budget]
       [--replay runs/sujecki2026-replay] [--paper-sensing runs/sujecki2026-paper-sensing]
       [--out reports/sujecki2026] [--render-only]
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path
from statistics import fmean
from typing import Any

PAPER_HOURS = 5.4  # the paper: about 5.4 GPU-hours of training in Unity (sum of Tables 3-15)
VARIANTS = ("noise_dr", "equal_budget", "paper_sensing")
GRADIENT_KEYS = ("losses/grad_norm", "losses/grad_variance", "losses/grad_snr")

# --- collect ---------------------------------------------------------------------------------


def _load(path: Path) -> dict[str, Any]:
    return dict(json.loads(path.read_text(encoding="utf-8")))


def _write(path: Path, value: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(value, indent=1) + "\n", encoding="utf-8")


def _strip(value: Any) -> Any:
    """A results.json tree without the kept episode paths and their obstacles."""
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in ("trajectories", "obstacles")}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def _render(run: Path, out: Path) -> None:
    cmd = [sys.executable, "-m", "uavspec.cli", "report", str(run), "--out", str(out)]
    subprocess.run(cmd, check=True)


def _manifest(run: Path) -> dict[str, Any]:
    """manifest.json, with the default SQLite storage shown relative to the run folder."""
    manifest = _load(run / "manifest.json")
    if str(manifest.get("storage", "")).endswith("/optuna.db"):
        manifest["storage"] = "sqlite:///RUN/optuna.db"
    return manifest


def _selected(algo: dict[str, Any], stage_index: int = -1) -> dict[str, Any] | None:
    stage = algo["stages"][stage_index]
    return next((t for t in stage["trials"] if t["slot"] == stage["selected_slot"]), None)


def _copy_checkpoint(run: Path, results: dict[str, Any], label: str, target: Path) -> None:
    trial = _selected(results["algorithms"][label])
    if trial is None or not trial.get("checkpoint"):
        raise SystemExit(f"{run}: no selected {label} checkpoint to copy")
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(run / trial["checkpoint"], target)


def _gradients(run: Path, results: dict[str, Any], label: str) -> dict[str, Any]:
    """Per stage, the selected trial's gradient statistics and training return per update."""
    stages = []
    for stage in results["algorithms"][label]["stages"]:
        trial = next((t for t in stage["trials"] if t["slot"] == stage["selected_slot"]), None)
        if trial is None:
            continue
        rows = [json.loads(line) for line in (run / trial["metrics_file"]).read_text().splitlines()]
        rows = [r for r in rows if any(k in r for k in GRADIENT_KEYS)]
        stages.append(
            {
                "stage": stage["name"],
                "slot": stage["selected_slot"],
                "updates": [
                    {
                        "step": r.get("step"),
                        "return": r.get("charts/episodic_return"),
                        "success": r.get("charts/success_rate"),
                        **{k.removeprefix("losses/"): r.get(k) for k in GRADIENT_KEYS},
                    }
                    for r in rows
                ],
            }
        )
    return {"algorithm": label, "stages": stages}


def collect(args: argparse.Namespace, out: Path) -> None:
    run = Path(args.run)
    for name in ("report.md", "plots", "tables", "replay", "checkpoints", *VARIANTS):
        target = out / name
        if target.is_dir():
            shutil.rmtree(target)
        elif target.exists():
            target.unlink()
    out.mkdir(parents=True, exist_ok=True)
    _render(run, out)
    results = _load(run / "results.json")
    shutil.copyfile(run / "results.json", out / "results.json")
    _write(out / "manifest.json", _manifest(run))
    for label in results["algorithms"]:
        _copy_checkpoint(run, results, label, out / "checkpoints" / f"{label}.pt")
    for name in VARIANTS:
        source = getattr(args, name)
        if not source or not (Path(source) / "results.json").is_file():
            continue
        variant = _load(Path(source) / "results.json")
        _write(out / name / "results.json", _strip(variant))
        _write(out / name / "manifest.json", _manifest(Path(source)))
        if name == "noise_dr":
            _copy_checkpoint(Path(source), variant, "ppo", out / "checkpoints" / "ppo_noise_dr.pt")
        if name == "equal_budget":
            _write(out / name / "gradients.json", _gradients(Path(source), variant, "reinforce"))
    if args.replay and (Path(args.replay) / "results.json").is_file():
        _render(Path(args.replay), out / "replay")
        shutil.copyfile(Path(args.replay) / "results.json", out / "replay" / "results.json")
        _write(out / "replay" / "manifest.json", _manifest(Path(args.replay)))


# --- render ----------------------------------------------------------------------------------


def _optional(path: Path) -> dict[str, Any] | None:
    return _load(path) if path.is_file() else None


def _pct(x: float | None) -> str:
    return "–" if x is None else f"{100 * x:.0f} %"


def _interval(pair: list[float] | None) -> str:
    return "" if not pair else f" [{100 * pair[0]:.0f}, {100 * pair[1]:.0f}]"


def _count(x: float | None) -> str:
    return "–" if x is None else f"{x:.0f}"


def _provenance(manifest: dict[str, Any]) -> str:
    git = manifest.get("git") or {}
    commit = str(git.get("commit") or "unknown")[:10]
    return f"`{commit}`" + (" (with uncommitted changes)" if git.get("dirty") else "")


def _cell(algo: dict[str, Any] | None, name: str) -> dict[str, Any] | None:
    if algo is None:
        return None
    return (algo.get("scenarios") or {}).get(name)


def _single(cell: dict[str, Any] | None) -> str:
    """The selected policy's result in one cell: successes/episodes [interval]."""
    if not cell or not cell.get("evaluation"):
        return "–"
    ev = cell["evaluation"]
    return f"{ev['successes']}/{ev['episodes']}{_interval(ev.get('success_interval'))}"


def _seeds(cell: dict[str, Any] | None) -> str:
    """The repeat seeds in one cell: mean [interval] (each seed's rate)."""
    rep = (cell or {}).get("seed_repeats")
    if not rep:
        return "–"
    rates = ", ".join(_pct(r) for r in rep["success_rates"])
    return f"{_pct(rep['mean'])}{_interval(rep.get('interval'))} ({rates})"


def _failures(cell: dict[str, Any] | None) -> str:
    """The outcomes other than success of the selected policy in one cell."""
    if not cell or not cell.get("evaluation"):
        return "–"
    outcomes = cell["evaluation"]["outcomes"]
    return ", ".join(f"{k} {v}" for k, v in outcomes.items() if k != "success" and v) or "none"


def _scenario_names(results: dict[str, Any], wanted: str) -> list[str]:
    algo = next(iter(results["algorithms"].values()))
    return [n for n, c in (algo.get("scenarios") or {}).items() if c.get("set") == wanted]


def _what(spec: dict[str, Any], name: str) -> str:
    for cell in (spec.get("evaluation") or {}).get("scenarios") or []:
        if cell.get("name") == name:
            overrides = cell.get("overrides") or {}
            return "; ".join(f"`{k}`: {json.dumps(v)}" for k, v in overrides.items()) or (
                f"`{cell.get('spec')}`" if cell.get("spec") else "the trees stage, fresh layouts"
            )
    return ""


def _budget(algo: dict[str, Any]) -> str:
    steps = []
    for stage in algo["stages"]:
        trial = next((t for t in stage["trials"] if t["slot"] == stage["selected_slot"]), {})
        step = (trial.get("final_metrics") or {}).get("global_step")
        steps.append("–" if step is None else f"{int(step):,}")
    return " / ".join(steps)


def _suite_table(
    results: dict[str, Any], equal: dict[str, Any] | None, names: list[str], manifest: dict
) -> list[str]:
    """One row per cell: PPO (selected, how it fails, repeat seeds), REINFORCE (selected,
    repeat seeds) where the run trained it, and REINFORCE at PPO's budget when given."""
    algos = results["algorithms"]
    spec = manifest.get("spec") or {}
    columns: list[tuple[str, str, Any]] = []  # (header, alignment, cell -> text)
    if "ppo" in algos:
        columns += [
            ("PPO (selected)", "---:", lambda n: _single(_cell(algos["ppo"], n))),
            ("how it fails", "---", lambda n: _failures(_cell(algos["ppo"], n))),
            ("PPO, repeat seeds", "---", lambda n: _seeds(_cell(algos["ppo"], n))),
        ]
    if "reinforce" in algos:
        columns += [
            ("REINFORCE (selected)", "---:", lambda n: _single(_cell(algos["reinforce"], n))),
            ("REINFORCE, repeat seeds", "---", lambda n: _seeds(_cell(algos["reinforce"], n))),
        ]
    eq = (equal or {}).get("algorithms", {}).get("reinforce")
    if eq is not None:
        columns += [
            ("REINFORCE at PPO's budget (selected)", "---:", lambda n: _single(_cell(eq, n))),
            ("at PPO's budget, repeat seeds", "---", lambda n: _seeds(_cell(eq, n))),
        ]
    lines = [
        "| cell | what differs from training | " + " | ".join(c[0] for c in columns) + " |",
        "| --- | --- | " + " | ".join(c[1] for c in columns) + " |",
    ]
    for name in names:
        cells = " | ".join(c[2](name) for c in columns)
        lines.append(f"| `{name}` | {_what(spec, name)} | {cells} |")
    return lines


WHY = {
    "high_targets": "the targets sit above anything the trees stage drew (2-10 m), among "
    "trunks up to 14 m tall: the policy was never rewarded for climbing past 10 m, and the "
    "training seeds disagree on whether it does",
    "ray_noise": "every element of every ray reading carries noise of 5 % of the range, which "
    "the policy never saw in training; the noise-randomised variant below is the answer",
    "dense_trees": "more trunks than the trees stage ever drew (14-18 against 4-12): "
    "gaps narrower than in training",
}
"""Why a harder cell may be harder: interpretation, printed only where the cell is below
:data:`TARGET` (its numbers come from the results)."""

TARGET = 0.9


def _harder_lines(results: dict[str, Any], names: list[str]) -> list[str]:
    """One line per final cell where PPO's repeat-seed mean is below :data:`TARGET`."""
    lines = []
    for name in names:
        cell = _cell(results["algorithms"].get("ppo"), name) or {}
        rep = cell.get("seed_repeats") or {}
        if not rep or rep["mean"] >= TARGET:
            continue
        seeds = ", ".join(_pct(r) for r in rep["success_rates"])
        reason = WHY.get(name, "see report.md for its outcomes")
        lines.append(
            f"- `{name}`: {100 * rep['mean']:.1f} % over the seeds ({seeds}); the selected policy's "
            f"failures: {_failures(cell)}. {reason[0].upper() + reason[1:]}."
        )
    if not lines:
        return []
    return [
        f"Cells where PPO stays below {_pct(TARGET)} (said plainly rather than left out):",
        "",
        *lines,
        "",
    ]


def _noise_lines(noise: dict[str, Any] | None) -> list[str]:
    if noise is None:
        return ["`noise.json` is not there yet: run `runners/sujecki2026_noise.py`.", ""]
    levels = noise["levels"]
    labels = list(dict.fromkeys(r["checkpoint"] for r in noise["rows"]))
    cell = {(r["checkpoint"], r["noise_std"]): r for r in noise["rows"]}
    lines = [
        f"Deterministic attempts in `{noise['spec']}` (the development set's mirrored layout "
        f"family) at each ray noise level (std as a fraction of the 30 m ray range), "
        f"{noise['layouts']} fixed layouts x {noise['episodes_per_layout']} starts; the "
        "interval is the layout bootstrap. `ppo` is the study's policy (trained noise-free), "
        "`ppo_noise_dr` the same protocol with the ray noise std drawn per episode from "
        "uniform[0, 0.08] in the trees stage (`specs/sujecki2026/noise_dr.yaml`).",
        "",
        "| policy | " + " | ".join(f"noise {100 * v:g} %" for v in levels) + " |",
        "| --- | " + " | ".join("---:" for _ in levels) + " |",
    ]
    for label in labels:
        values = [
            f"{_pct(cell[(label, v)]['success_rate'])}{_interval(cell[(label, v)]['interval'])}"
            for v in levels
        ]
        lines.append(f"| `{label}` | " + " | ".join(values) + " |")
    return [*lines, ""]


def _gradient_lines(gradients: dict[str, Any] | None) -> list[str]:
    if gradients is None:
        return []
    lines = [
        "REINFORCE's gradient, per update of its selected trial in each stage (first and last "
        "tenth of the updates): the signal-to-noise ratio is |mean gradient|² over the variance "
        "of the per-episode gradient estimates; near or below 1 the update direction is mostly "
        "noise.",
        "",
        "| stage | updates | SNR first → last tenth | gradient variance first → last | "
        "training return first → last |",
        "| --- | ---: | --- | --- | --- |",
    ]

    def span(rows: list[dict[str, Any]], key: str) -> str:
        values = [r[key] for r in rows if r.get(key) is not None]
        if not values:
            return "–"
        k = max(1, len(values) // 10)
        return f"{fmean(values[:k]):.3g} → {fmean(values[-k:]):.3g}"

    for stage in gradients["stages"]:
        rows = stage["updates"]
        lines.append(
            f"| {stage['stage']} | {len(rows)} | {span(rows, 'grad_snr')} | "
            f"{span(rows, 'grad_variance')} | {span(rows, 'return')} |"
        )
    return [*lines, ""]


def _stage_rows(results: dict[str, Any], paper: dict[str, Any]) -> list[str]:
    rows = []
    for label, algo in results["algorithms"].items():
        for stage in algo["stages"]:
            trial = next((t for t in stage["trials"] if t["slot"] == stage["selected_slot"]), {})
            ours = trial.get("final_metrics", {})
            theirs = paper.get("stages", {}).get(stage["name"], {}).get(label, {})
            decided = stage.get("decided_by")
            rows.append(
                f"| {label} | {stage['name']} | slot {stage['selected_slot']} of "
                f"{len(stage['trials'])} ({decided}) | "
                f"{theirs.get('charts/episodic_return', '–')} | "
                f"{ours.get('eval/episodic_return', float('nan')):.1f} | "
                f"{theirs.get('charts/episode_length', '–')} | "
                f"{ours.get('eval/episode_length', float('nan')):.1f} | "
                f"{_pct(ours.get('eval/success_rate'))} |"
            )
    return rows


def _wall(results: dict[str, Any]) -> str:
    return f"{float(results['timing']['wall_time_s']) / 60:.1f} min"


def _embedded(path: Path) -> list[str]:
    """A generated Markdown page without its title, and a link to it."""
    body = path.read_text(encoding="utf-8").splitlines()
    if body and body[0].startswith("# "):
        body = body[2:] if len(body) > 1 and not body[1].strip() else body[1:]
    return [*body, "", f"([{path.name}]({path.name}))"]


def readme(out: Path) -> str:
    results = _load(out / "results.json")
    manifest = _load(out / "manifest.json")
    variants = {name: _optional(out / name / "results.json") for name in VARIANTS}
    manifests = {name: _optional(out / name / "manifest.json") for name in VARIANTS}
    replay = _optional(out / "replay" / "results.json")
    noise = _optional(out / "noise.json")
    gradients = _optional(out / "equal_budget" / "gradients.json")
    paper = ((manifest.get("spec") or {}).get("report") or {}).get("paper") or {}
    paper_eval = paper.get("evaluation", {})
    algos = results["algorithms"]
    equal = variants["equal_budget"]
    final, development = _scenario_names(results, "final"), _scenario_names(results, "development")
    made = [f"the study {_provenance(manifest)}"]
    made += [f"{n} {_provenance(m)}" for n, m in manifests.items() if m]
    replay_manifest = _optional(out / "replay" / "manifest.json")
    if replay_manifest:
        made.append(f"replay {_provenance(replay_manifest)}")
    lines = [
        "# Sujecki & Frąszczak (Sensors 2026) reproduced with uavspec",
        "",
        "Produced by `make sujecki2026` (runs of `specs/sujecki2026/study.yaml` and its "
        f"variants, then the runners), at commits: {', '.join(made)}. Every number of ours "
        "below is read by `runners/sujecki2026_report.py` from the JSON files in this folder; "
        "the full rendered report (Tables 2-17, Figures 5-7, every evaluation cell, "
        "trajectories) is [report.md](report.md).",
        "",
        "## Headline: the final held-out suite",
        "",
        "Run once, at the end of the study; no setting of the study was chosen on it (its "
        "cost was measured once on the previous study's policy while the suite was written). "
        "Each cell is 20 fixed tree layouts x 25 start and target draws, met by every policy "
        "alike. Success rates with 95 % intervals that respect how the episodes were drawn: "
        "a bootstrap over the 20 layouts for one policy, a two-level bootstrap (training "
        "seeds, then layouts) for the 3 repeated seeds; never a pooled interval over episodes "
        "that share a layout. What each cell changes and why is in "
        "[specs/sujecki2026/final_suite.md](../../specs/sujecki2026/final_suite.md).",
        "",
        *_suite_table(results, equal, final, manifest),
        "",
        *_harder_lines(results, final),
        f"Budgets of the selected trials (env steps, open field / vertical / trees): PPO "
        f"{_budget(algos['ppo'])}; REINFORCE {_budget(algos['reinforce'])}"
        + (
            f"; REINFORCE at PPO's budget {_budget(equal['algorithms']['reinforce'])}"
            if equal
            else ""
        )
        + ". The paper's unseen test: PPO "
        f"{_count(paper_eval.get('ppo', {}).get('successes'))}/100, REINFORCE "
        f"{_count(paper_eval.get('reinforce', {}).get('successes'))}/100 (one layout, one "
        f"training run). Whole study: {_wall(results)} wall-clock on 2 CPU cores "
        f"(`--jobs 2`); the paper: about {PAPER_HOURS} GPU-hours.",
        "",
        "## Development set",
        "",
        "The numbers the study's choices (budgets, search ranges, reward weights) were made "
        "on; `mirrored` is the old 'unseen' test, which is training turned by 180° for "
        "egocentric sensors (see final_suite.md), kept here and no longer a generalisation "
        "claim.",
        "",
        *_suite_table(results, equal, development, manifest),
        "",
        "## Ray noise",
        "",
        *_noise_lines(noise),
        *(
            [
                "The noise-randomised PPO on the final suite (its own selection and repeat "
                f"seeds; {_wall(variants['noise_dr'])}):",
                "",
                *_suite_table(variants["noise_dr"], None, final, manifest),
                "",
            ]
            if variants["noise_dr"]
            else []
        ),
        "```sh",
        "uavspec evaluate reports/sujecki2026/checkpoints/ppo_noise_dr.pt "
        "specs/sujecki2026/test_unseen.yaml --set sensors.0.noise_std=0.05",
        "uavspec evaluate reports/sujecki2026/checkpoints/ppo.pt specs/sujecki2026/study.yaml "
        "--scenario in_distribution   # one cell of results.json, exactly",
        "```",
        "",
        "## REINFORCE vs PPO like for like",
        "",
        "study.yaml gives REINFORCE the paper's episode budgets (250 / 260 / 260 episodes) and "
        "PPO far more steps; `equal_budget.yaml` gives REINFORCE PPO's steps in every stage "
        "(its columns above). Both REINFORCE runs take the log-probability of the raw Gaussian "
        "sample (the env gets the clamped action) with a mean baseline and a fixed std; the "
        "paper's variant (no baseline, learned std) is the replay's.",
        "",
        *_gradient_lines(gradients),
        "## Stage by stage (selected trials; Tables 6, 11, 16)",
        "",
        "Returns differ in scale, not only in quality: the paper's reward weights are "
        "unpublished, ours give +50 (plus a time bonus) for the target. Ours are the last "
        "evaluation of the selected trial (deterministic policy, training scenario of the "
        "stage); in brackets what decided the selection (the select metric, or the declared "
        "tie-breaker when the metric tied).",
        "",
        "| algorithm | stage | selected | paper return | our return | paper length | "
        "our length | our success |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |",
        *_stage_rows(results, paper),
        "",
        "Search: stages 1-2 use TPE with 2 random start-up trials and the median pruner from "
        "the second evaluation, so that both act within 4 trials; the trees stage's 2 trials "
        "are declared random search (TPE cannot act within 2).",
        "",
    ]
    if replay is not None:
        lines += [
            "## The paper's own settings (replay.yaml)",
            "",
            "Each test of Tables 2, 4, 7, 9, 12 and 14 replayed as one trial with the paper's "
            "budgets and cadence (one env: PPO updates every 150-200 steps, REINFORCE after "
            "every episode), the paper's chosen tests carried (`select.slot`), its REINFORCE "
            "(no baseline, learned std) and its reward forms; "
            f"{_wall(replay)}. Full report: [replay/report.md](replay/report.md).",
            "",
            *_suite_table(replay, None, _scenario_names(replay, "final"), manifest),
            "",
        ]
    sensing = variants["paper_sensing"]
    if sensing is not None:
        lines += [
            "## The paper's sensing exactly (paper_sensing.yaml)",
            "",
            "The same study without the target bearing sensor: rays and IMU only (143 "
            f"observations), the target seen only when a ray hits it; {_wall(sensing)}.",
            "",
            *_suite_table(sensing, None, _scenario_names(sensing, "final"), manifest),
            "",
        ]
    if (out / "ablation.md").is_file():
        lines += ["## Observation ablation", "", *_embedded(out / "ablation.md"), ""]
    lines += [
        "## What differs from the paper",
        "",
        "- Simulator: an analytic batched quadrotor (X frame, first-order rotor lag, linear "
        "drag, cascaded PID attitude → rates → motors; 50 Hz physics, a decision every 5 "
        "steps) instead of Unity/PhysX; crashes and success are decided on every physics "
        "step's swept segment. The paper's cascade also has a position loop and its target is "
        "a ground location; ours is a 1.5 m sphere in the air.",
        "- Observations: 147 (27 sphere-cast rays x 5, IMU 8, target bearing and distance 4); "
        "the bearing is ours (the paper's agent sees the target through its rays only: "
        "`paper_sensing.yaml` and the ablation's `no_target_bearing`).",
        "- Rewards: the 14 terms with our weights (unpublished in the paper) plus "
        "`out_of_bounds` (our world has a ceiling); approach and moving-away as progress "
        "terms, the trigger as a dense zone; the replay uses the paper's forms (per-step "
        "indicators, a trigger on entry, `stable_flight`).",
        "- Stage 3 draws 4-12 trees per episode; the replay's stage 2 places 1-2 trees on the "
        "path as the paper's second configuration does.",
        "",
    ]
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", default="runs/sujecki2026")
    parser.add_argument("--noise-dr", dest="noise_dr", default="runs/sujecki2026-noise-dr")
    parser.add_argument(
        "--equal-budget", dest="equal_budget", default="runs/sujecki2026-equal-budget"
    )
    parser.add_argument(
        "--paper-sensing", dest="paper_sensing", default="runs/sujecki2026-paper-sensing"
    )
    parser.add_argument("--replay", default="runs/sujecki2026-replay")
    parser.add_argument("--out", default="reports/sujecki2026")
    parser.add_argument(
        "--render-only", action="store_true", help="write README.md from the files in --out"
    )
    args = parser.parse_args()
    out = Path(args.out)
    if not args.render_only:
        collect(args, out)
    (out / "README.md").write_text(readme(out) + "\n", encoding="utf-8")
    print(f"wrote {out}/README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
