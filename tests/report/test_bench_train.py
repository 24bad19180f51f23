"""The trainer benchmark's pure parts (statistics, report from JSON) and its SB3 set-up."""

from __future__ import annotations

import copy
import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest
import torch

RUNNERS = Path(__file__).resolve().parents[2] / "runners"


def _load(name: str) -> ModuleType:
    if str(RUNNERS) not in sys.path:
        sys.path.insert(0, str(RUNNERS))
    spec = importlib.util.spec_from_file_location(name, RUNNERS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


report = _load("bench_train_report")


# --- statistics -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("df", "expected"),
    [
        (1, 12.7062),
        (2, 4.30265),
        (3, 3.18245),
        (4, 2.77645),
        (5, 2.57058),
        (9, 2.26216),
        (30, 2.04227),
    ],
)
def test_t_quantile_matches_the_tables(df: int, expected: float) -> None:
    assert report.t_quantile(0.975, df) == pytest.approx(expected, abs=2e-4)


def test_t_interval_known_answer() -> None:
    mean, low, high = report.t_interval([1.0, 2.0, 3.0, 4.0, 5.0])
    half = 2.776445 * np.sqrt(2.5) / np.sqrt(5)  # t_{0.975, 4} * s / sqrt(n)
    assert (mean, low, high) == pytest.approx((3.0, 3.0 - half, 3.0 + half), abs=1e-4)


def test_first_reach_is_the_first_checkpoint_at_or_above_the_threshold() -> None:
    points = [
        {"step": s, "seconds": s / 10, "success": r} for s, r in [(1, 0.5), (2, 0.8), (3, 0.9)]
    ]
    assert report.first_reach(points, 0.8) == points[1]
    assert report.first_reach(points, 0.95) is None


def test_bootstrap_ratio_resamples_seeds_in_pairs() -> None:
    # seconds that differ a lot between seeds but keep a fixed ratio 2 within each seed: a
    # paired bootstrap has no spread, an unpaired one would
    denom = [1.0, 5.0, 9.0, 2.0, 30.0]
    assert report.bootstrap_ratio([2 * d for d in denom], denom) == pytest.approx((2, 2, 2))
    ratio, low, high = report.bootstrap_ratio([3.0, 1.0, 4.0, 1.0, 5.0], [2.0, 2.0, 2.0, 2.0, 2.0])
    assert ratio == pytest.approx(1.4)
    assert low < ratio < high
    assert report.bootstrap_ratio([3.0, 1.0, 4.0, 1.0, 5.0], [2.0] * 5) == (ratio, low, high)


# --- a synthetic results file ------------------------------------------------------------------


def _run(seed: int, successes: list[float], seconds_per_checkpoint: float) -> dict[str, Any]:
    checkpoints = [
        {"step": 1000 * (i + 1), "seconds": seconds_per_checkpoint * (i + 1), "success": s}
        | {"return": 10 * s}
        for i, s in enumerate(successes)
    ]
    total = seconds_per_checkpoint * len(successes)
    return {
        "seed": seed,
        "checkpoints": checkpoints,
        "env_steps": 1000 * len(successes),
        "train_seconds": total,
        "steps_per_second": 1000 * len(successes) / total,
    }


def _results() -> dict[str, Any]:
    return {
        "meta": {
            "command": "python runners/bench_train.py --seeds 3",
            "render_command": "python runners/bench_train.py --render-only",
            "json": "train.json",
            "commit": "abc1234",
            "date": "2026-12-14 00:00 UTC",
            "machine": {
                "cpu": "cpu",
                "cores": 2,
                "torch_threads": 1,
                "omp_num_threads": "1",
                "python": "3.11",
                "torch": "2",
                "sb3": "2",
            },
            "full_budget_options": {"seeds": 5},
            "total_wall_seconds": 90.0,
            "full_budget": False,
        },
        "budget": {
            "spec": "specs/quickstart.yaml",
            "seeds": [0, 1, 2],
            "timesteps": 3000,
            "eval_every": 1000,
            "eval_episodes": 10,
            "eval_seed": 1,
            "threshold": 0.8,
        },
        "configs": {
            "uavspec": {"num_envs": 32},
            "sb3": {"n_envs": 32},
            "sb3_env": "batched",
            "matched": [["parallel envs", "num_envs=32", "n_envs=32"]],
            "differences": ["value clipping"],
        },
        "runs": {
            # uavspec reaches 80 % at the 2nd checkpoint on every seed, 1 s per checkpoint
            "uavspec": [_run(k, [0.2, 0.85, 0.9], 1.0) for k in range(3)],
            # SB3 reaches it at the 3rd on seeds 0 and 1 (3 s per checkpoint), never on seed 2
            "sb3": [
                _run(0, [0.1, 0.5, 0.8], 3.0),
                _run(1, [0.1, 0.6, 0.9], 3.0),
                _run(2, [0.1, 0.2, 0.3], 3.0),
            ],
        },
    }


def test_summarise_counts_reached_seeds_and_pairs_the_ratio() -> None:
    summary = report.summarise(_results())
    ours, sb3 = summary["frameworks"]["uavspec"], summary["frameworks"]["sb3"]
    assert (ours["seeds_reached"], sb3["seeds_reached"]) == (3, 2)
    assert ours["steps_to_threshold"] == pytest.approx([2000, 2000, 2000])
    assert sb3["seconds_to_threshold"][0] == pytest.approx(9.0)
    # the ratio is over seeds 0 and 1 only (seed 2 of SB3 never reached 80 %): 9 s / 2 s
    assert summary["paired_seeds_reached"] == 2
    assert summary["seconds_ratio"] == pytest.approx([4.5, 4.5, 4.5])
    assert [p["mean"] for p in sb3["success"]] == pytest.approx([0.1, 13 / 30, 2.0 / 3])
    # the t interval of a rate stays within [0, 1] (0.8, 0.9, 0.3: t gives [-0.13, 1.47])
    assert (sb3["success"][2]["low"], sb3["success"][2]["high"]) == (0.0, 1.0)
    assert ours["success"][1]["high"] == pytest.approx(0.85)  # all equal: no spread


def test_summarise_refuses_checkpoints_at_different_steps() -> None:
    results = _results()
    results["runs"]["sb3"][1]["checkpoints"][0]["step"] = 1024
    with pytest.raises(ValueError, match="different"):
        report.summarise(results)


def test_summarise_refuses_checkpoints_after_different_updates() -> None:
    results = _results()
    for name in ("uavspec", "sb3"):
        for run in results["runs"][name]:
            for i, point in enumerate(run["checkpoints"]):
                point["iterations"] = i + 1
    report.summarise(results)  # the same steps after the same updates: fine
    results["runs"]["sb3"][0]["checkpoints"][1]["iterations"] = 1  # one rollout earlier
    with pytest.raises(ValueError, match="seed 0"):
        report.summarise(results)


def test_markdown_reads_its_numbers_from_the_results() -> None:
    results = _results()
    text = report.render_markdown(
        results, report.summarise(results), {"steps": "a", "seconds": "b"}
    )
    assert "4.50 [4.50, 4.50]x" in text
    assert "| seeds reaching 80% | 3/3 | 2/3 |" in text
    assert "commit `abc1234`" in text
    assert "Smoke-test budget" in text
    changed = copy.deepcopy(results)
    for run in changed["runs"]["sb3"]:
        for point in run["checkpoints"]:
            point["seconds"] *= 2
    changed["meta"]["full_budget"] = True
    text = report.render_markdown(
        changed, report.summarise(changed), {"steps": "a", "seconds": "b"}
    )
    assert "9.00 [9.00, 9.00]x" in text
    assert "Smoke-test budget" not in text


def test_write_report_rebuilds_markdown_and_plots_from_json(tmp_path: Path) -> None:
    import json

    (tmp_path / "train.json").write_text(json.dumps(_results()))
    report.write_report(tmp_path / "train.json", tmp_path / "train.md", tmp_path / "plots")
    text = (tmp_path / "train.md").read_text()
    assert "](plots/train_success_vs_steps.png)" in text
    assert (tmp_path / "plots" / "train_success_vs_seconds.png").stat().st_size > 1000


# --- the SB3 side ---------------------------------------------------------------------------


def test_sb3_step_infos_follow_sb3_conventions() -> None:
    sb3 = _load("bench_train_sb3")
    final = np.empty(3, dtype=object)
    final[1], final[2] = np.array([1.0, 2.0]), np.array([3.0, 4.0])
    infos = {"final_obs": final, "_final_obs": np.array([False, True, True])}
    dones, out = sb3.sb3_step_infos(
        np.array([False, True, False]), np.array([False, False, True]), infos
    )
    assert dones.tolist() == [False, True, True]
    assert out[0] == {}
    assert out[1]["TimeLimit.truncated"] is False  # a crash or success: no bootstrap
    assert out[2]["TimeLimit.truncated"] is True
    np.testing.assert_array_equal(out[2]["terminal_observation"], [3.0, 4.0])


def test_sb3_model_is_built_with_our_settings() -> None:
    pytest.importorskip("stable_baselines3")
    sb3 = _load("bench_train_sb3")
    import uavspec
    from uavspec.algos.ppo.config import PPOConfig

    c = PPOConfig(num_envs=4, num_steps=16, num_minibatches=2, learning_rate=1e-3, gamma=0.98)
    spec = uavspec.load_spec("specs/quickstart.yaml")
    model, norm = sb3.build_sb3(sb3.sb3_hyperparams(c), sb3.batched_vec_env(spec, 4, 3), seed=3)
    assert (model.n_envs, model.n_steps, model.batch_size, model.n_epochs) == (4, 16, 32, 4)
    assert (model.gamma, model.gae_lambda, model.ent_coef, model.vf_coef) == (0.98, 0.95, 0, 0.25)
    assert model.clip_range(1.0) == 0.2
    assert model.lr_schedule(0.5) == pytest.approx(5e-4)  # linear to 0, as anneal_lr
    assert (norm.norm_obs, norm.norm_reward, norm.gamma, norm.clip_obs) == (True, True, 0.98, 10)
    assert model.policy.net_arch == {"pi": [64, 64], "vf": [64, 64]}
    assert float(model.policy.log_std.detach().mean()) == c.log_std_init
    # the same first training episodes as uavspec's trainer (env seeded and reset with seed 3)
    first = model.env.venv.reset()
    ours, _ = uavspec.make_vec_env(spec, 4, seed=3).reset(seed=3)
    np.testing.assert_array_equal(first, ours)


def test_sb3_hyperparams_refuse_what_sb3_cannot_match() -> None:
    sb3 = _load("bench_train_sb3")
    from uavspec.algos.ppo.config import PPOConfig

    assert sb3.sb3_hyperparams(PPOConfig(anneal_lr=False))["learning_rate"] == 3e-4
    with pytest.raises(ValueError, match="dual-clip"):
        sb3.sb3_hyperparams(PPOConfig(dual_clip=3.0))
    with pytest.raises(ValueError, match="net_arch"):
        sb3.sb3_hyperparams(PPOConfig(critic={"hidden": [128, 128]}))


def test_sb3_policy_sees_normalised_observations() -> None:
    pytest.importorskip("stable_baselines3")
    sb3 = _load("bench_train_sb3")
    import uavspec
    from uavspec.algos.ppo.config import PPOConfig

    c = PPOConfig(num_envs=2, num_steps=8, num_minibatches=1)
    spec = uavspec.load_spec("specs/quickstart.yaml")
    model, norm = sb3.build_sb3(sb3.sb3_hyperparams(c), sb3.batched_vec_env(spec, 2, 0), seed=0)
    rng = np.random.default_rng(0)
    size = norm.observation_space.shape[0]
    norm.obs_rms.mean, norm.obs_rms.var = rng.normal(size=size), rng.uniform(0.5, 4, size=size)
    gen = torch.Generator().manual_seed(0)
    model.policy.action_net.weight.data.normal_(generator=gen)  # a policy that reacts to obs
    obs = rng.normal(size=(3, size)).astype(np.float32)
    z = np.clip((obs - norm.obs_rms.mean) / np.sqrt(norm.obs_rms.var + 1e-8), -10, 10)
    expected, _ = model.predict(z.astype(np.float32), deterministic=True)
    np.testing.assert_allclose(sb3.sb3_act(model, norm)(obs), expected, rtol=1e-6)
    raw, _ = model.predict(obs, deterministic=True)
    assert not np.allclose(raw, expected)


def test_both_frameworks_are_scored_at_the_same_steps(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    bench = _load("bench_train")
    sb3 = sys.modules["bench_train_sb3"]
    from gymnasium.vector import AutoresetMode

    import uavspec
    from uavspec.algos.ppo.config import PPOConfig

    bench.RUN_DIR = tmp_path
    c = PPOConfig(num_envs=2, num_steps=8, num_minibatches=2, update_epochs=1, total_timesteps=64)
    spec = uavspec.load_spec("specs/quickstart.yaml")
    env = uavspec.make_vec_env(spec, 2, seed=1, autoreset_mode=AutoresetMode.SAME_STEP)
    evaluate = bench.EvalTimer(env)
    ours = bench.run_uavspec(c, spec, 0, 32, evaluate)
    theirs = bench.run_sb3(sb3.sb3_hyperparams(c), sb3.batched_vec_env, spec, 0, 32, evaluate)
    assert [p["step"] for p in ours["checkpoints"]] == [32, 64]
    assert [p["step"] for p in theirs["checkpoints"]] == [32, 64]
    # scored after the update of the rollout that reached the step (16 steps per rollout)
    assert [p["iterations"] for p in ours["checkpoints"]] == [2, 4]
    assert [p["iterations"] for p in theirs["checkpoints"]] == [2, 4]
    assert (ours["env_steps"], theirs["env_steps"]) == (64, 64)
    assert all(
        0 <= p["seconds"] <= r["train_seconds"] for r in (ours, theirs) for p in r["checkpoints"]
    )
