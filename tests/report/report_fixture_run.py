"""A fake run directory for the report tests: results.json and metrics.jsonl files written from
seeded random curves. A TEST FIXTURE, not a result: no training happens here."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

STAGES = ("open_field", "trees")
ALGORITHMS = {"ppo": "ppo", "reinforce": "reinforce"}
TRIALS = 3
STEPS = (1000, 2000, 3000, 4000)


def _curve_rows(rng: np.random.Generator, kind: str) -> list[dict[str, Any]]:
    rows = []
    for step in STEPS:
        row: dict[str, Any] = {
            "step": step,
            "charts/episodic_return": float(rng.normal(2.0, 1.0)),
            "charts/episode_length": float(rng.uniform(50, 200)),
            "charts/success_rate": float(rng.uniform(0, 1)),
            "losses/policy_loss": float(rng.normal(0, 0.1)),
        }
        if kind == "ppo":
            row["losses/entropy"] = float(rng.uniform(1, 3))
            row["losses/explained_variance"] = float(rng.uniform(-1, 1))
        else:
            row["losses/std"] = float(rng.uniform(0.1, 1))
        rows.append(row)
    rows[-1]["losses/policy_loss"] = "nan"  # non-finite values are written as strings
    return rows


def _trial(run: Path, rng: np.random.Generator, kind: str, label: str, s: int, slot: int) -> dict:
    metrics_file = f"tb/{STAGES[s]}/{label}/slot-{slot}/metrics.jsonl"
    rows = _curve_rows(rng, kind)
    path = run / metrics_file
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(json.dumps(r, sort_keys=True) + "\n" for r in rows))
    lr = float(rng.uniform(1e-4, 1e-3))
    hyper = {"kind": kind, "name": None, "learning_rate": lr, "gamma": 0.99, "num_envs": 4}
    hyper["actor"] = {"hidden": [16, 16], "activation": "tanh"}
    failed = slot == 2 and s == 1
    evaluations = [
        {
            "step": r["step"],
            "success_rate": r["charts/success_rate"],
            "mean_return": r["charts/episodic_return"],
            "mean_length": r["charts/episode_length"],
            "source": "eval",
        }
        for r in rows
    ]
    carried = None
    if s > 0:  # the carried policy, evaluated before the stage trained
        carried = {"step": 0, "success_rate": 0.25 + 0.1 * slot, "mean_return": 0.5}
        carried.update(mean_length=150.0, source="eval")
    return {
        "slot": slot,
        "number": slot,
        "state": "FAIL" if failed else "COMPLETE",
        "fail_reason": "diverged: losses/policy_loss is nan" if failed else None,
        "params": {"learning_rate": lr},
        "hyperparameters": hyper,
        # the names the spec set; the reinforce trials lack them, as results written before
        "set_by_spec": ["actor.hidden", "num_envs"] if kind == "ppo" else None,
        "seed": 1000 * s + slot,
        "init_from": None if s == 0 else f"tb/{STAGES[0]}/{label}/slot-1/checkpoint.pt",
        "objective": None if failed else float(rng.uniform(0, 1)),
        "evaluations": evaluations,
        "carried_evaluation": carried,
        "final_metrics": {"charts/episodic_return": rows[-1]["charts/episodic_return"]},
        "checkpoint": None,
        "tb": str(Path(metrics_file).parent),
        "metrics_file": metrics_file,
        "timing": {
            "wall_time_s": float(rng.uniform(60, 1200)),
            "cpu_percent_mean": float(rng.uniform(5, 50)),
            "ram_percent_mean": float(rng.uniform(10, 30)),
            "gpu_percent_mean": None,
            "sps_mean": float(rng.uniform(1000, 5000)),
        },
    }


def _evaluation(rng: np.random.Generator, label: str) -> dict[str, Any]:
    outcomes = {"success": 7, "crash_ground": 1, "crash_obstacle": 1, "out_of_bounds": 0}
    outcomes["timeout"] = 1
    path = np.cumsum(rng.normal(0.3, 0.2, (20, 3)), axis=0) + np.array([0.0, 0.0, 2.0])
    return {
        "scenario": f"unseen_{label}",
        "episodes": 10,
        "successes": 7,
        "success_rate": 0.7,
        "success_interval": [0.3968, 0.8922],
        "outcomes": outcomes,
        "mean_return": float(rng.normal(3, 1)),
        "mean_length": 81.5,
        "mean_time_to_target_s": 8.15,
        "mean_path_length_m": 12.25,
        "mean_action_change": 0.0125,
        "trajectories": [
            {"outcome": "success", "positions": path.tolist(), "target": path[-1].tolist()},
            {"outcome": "crash_obstacle", "positions": (path * 0.5).tolist(), "target": [5, 5, 3]},
        ],
        "obstacles": {
            "cylinders": [[2.0, 1.0, 0.4, 8.0], [4.0, -1.0, 0.5, 6.0]],
            "boxes": [[1.0, 3.0, 1.0, 0.5, 0.5, 1.0]],
            "spheres": [[3.0, 3.0, 4.0, 0.6]],
        },
    }


def write_fake_run(run: Path, seed: int = 0) -> dict[str, Any]:
    """Write RUN/results.json and every trial's metrics.jsonl; return the results dict."""
    rng = np.random.default_rng(seed)
    algorithms: dict[str, Any] = {}
    for label, kind in ALGORITHMS.items():
        stages = []
        for s, name in enumerate(STAGES):
            trials = [_trial(run, rng, kind, label, s, slot) for slot in range(TRIALS)]
            stages.append(
                {
                    "name": name,
                    "index": s,
                    "study_name": f"fake:{label}:{name}",
                    "planned_trials": TRIALS,
                    "trials": trials,
                    "selected_slot": 1,
                    "select": {"metric": "eval/success_rate", "mode": "max", "last_k": 2},
                }
            )
        repeats = None
        if label == "ppo":
            repeats = {"seeds": [1, 2, 3], "success_rates": [0.6, 0.7, 0.8], "mean": 0.7}
            repeats.update(interval=[0.45, 0.95], evaluations=[])
        algorithms[label] = {
            "kind": kind,
            "stages": stages,
            "evaluation": _evaluation(rng, label),
            "seed_repeats": repeats,
        }
    results = {
        "schema": 1,
        "spec": {"name": "fake_study", "hash": "ab" * 32, "seed": seed},
        "stages": [{"index": i, "name": n} for i, n in enumerate(STAGES)],
        "algorithms": algorithms,
        "timing": {"started": "2026-01-01T00:00:00", "finished": "2026-01-01T01:00:00"},
    }
    results["timing"]["wall_time_s"] = 3600.0
    run.mkdir(parents=True, exist_ok=True)
    (run / "results.json").write_text(json.dumps(results, indent=2))
    return results


@pytest.fixture
def fake_run(tmp_path: Path) -> Path:
    """A fake run directory (seeded curves, not a result); import it into a test module."""
    run = tmp_path / "run"
    write_fake_run(run)
    return run
