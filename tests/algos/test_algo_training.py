"""Training runs end to end: deterministic files, logging, evaluation, early stop, divergence."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from algo_envs import make_pendulum
from algo_fast_configs import fast_config
from gymnasium.vector import VectorEnv, VectorWrapper
from gymnasium.wrappers.vector import TransformReward

from tests.algos.algo_fast_configs import ONE_AGENT_KINDS
from uavspec.algos import TrainResult, train
from uavspec.errors import DivergenceError
from uavspec.spec.models import AlgorithmSpec

KINDS = ONE_AGENT_KINDS
LOSSES = {
    "ddpg": {"policy_loss", "qf_values", "value_loss"},
    "ppo": {"approx_kl", "clipfrac", "dual_clip_fraction", "entropy", "explained_variance",
            "policy_loss", "policy_loss_var", "std", "unordinary_fraction", "value_loss"},
    "reinforce": {"grad_norm", "grad_snr", "grad_variance", "mean_return", "policy_loss", "std",
                  "value_loss"},
    "sac": {"alpha", "alpha_loss", "entropy", "policy_loss", "qf_values", "value_loss"},
}  # fmt: skip
"""The loss statistics each algorithm logs on every line of metrics.jsonl."""


def _run(
    kind: str, logdir: Path, seed: int = 0, make_env: Any = make_pendulum, **kw: Any
) -> TrainResult:
    algo = AlgorithmSpec.model_validate(fast_config(kind))
    return train(algo, make_env, seed=seed, logdir=logdir, **kw)


@pytest.mark.parametrize("kind", KINDS)
def test_same_seed_gives_identical_metrics_files(kind: str, tmp_path: Path) -> None:
    a = _run(kind, tmp_path / "a", seed=5)
    b = _run(kind, tmp_path / "b", seed=5)
    c = _run(kind, tmp_path / "c", seed=6)
    text = a.metrics.read_text()
    assert text == b.metrics.read_text()
    assert text != c.metrics.read_text()
    lines = [json.loads(line) for line in text.splitlines()]
    assert kind in LOSSES, f"list the losses {kind!r} logs in LOSSES"
    assert lines and all(
        {k.removeprefix("losses/") for k in line if k.startswith("losses/")} == LOSSES[kind]
        for line in lines
    )
    assert not any(k.startswith("perf/") for line in lines for k in line)
    assert a.final_metrics == b.final_metrics
    assert a.final_metrics["global_step"] >= 512


def test_run_folder_holds_events_metrics_perf_and_checkpoint(tmp_path: Path) -> None:
    result = _run("ppo", tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names[0] == "checkpoint.pt" and names[2:] == ["metrics.jsonl", "perf.jsonl"]
    assert names[1].startswith("events.out.tfevents.")
    events = (tmp_path / names[1]).read_bytes()
    for tag in (b"charts/episodic_return", b"losses/policy_loss", b"perf/sps", b"hparams"):
        assert tag in events
    assert result.perf is not None
    perf = [json.loads(line) for line in result.perf.read_text().splitlines()]
    assert {"perf/sps", "perf/wall_time_s", "perf/rollout_s", "perf/update_s"} <= set(perf[-1])
    assert "perf/gpu_percent" not in perf[-1]
    first = json.loads(result.metrics.read_text().splitlines()[0])
    for key in ("losses/value_loss", "losses/entropy", "losses/approx_kl", "losses/clipfrac"):
        assert key in first


class FakeUavInfos(VectorWrapper):
    """Adds uavspec-style infos: reward terms a = 0.25 r, b = 0.75 r, success iff return > -500."""

    def __init__(self, env: VectorEnv) -> None:
        super().__init__(env)
        self.observation_layout = ["cos", "sin", "omega"]

    def step(self, actions: np.ndarray):  # type: ignore[no-untyped-def]
        obs, rewards, terminated, truncated, infos = self.env.step(actions)
        infos = dict(infos)
        infos["reward_terms"] = {"a": 0.25 * rewards, "b": 0.75 * rewards}
        if "episode" in infos:
            episode = dict(infos["episode"])
            episode["success"] = episode["r"] > -500
            episode["outcome"] = np.where(episode["success"], "success", "timeout")
            infos["episode"] = episode
        return obs, rewards, terminated, truncated, infos


def test_reward_terms_success_outcomes_and_layout_are_logged(tmp_path: Path) -> None:
    algo = AlgorithmSpec.model_validate(fast_config("ppo", eval_episodes=2))
    make_env = lambda n, s: FakeUavInfos(make_pendulum(n, s))  # noqa: E731
    result = train(algo, make_env, seed=0, logdir=tmp_path, eval_every=256)
    lines = [json.loads(line) for line in result.metrics.read_text().splitlines()]
    ended = [line for line in lines if "charts/episodic_return" in line]
    assert ended
    for line in ended:
        total = line["reward_terms/a"] + line["reward_terms/b"]
        assert total == pytest.approx(line["charts/episodic_return"], rel=1e-9)
        assert line["reward_terms/b"] == pytest.approx(3 * line["reward_terms/a"], rel=1e-9)
        assert 0.0 <= line["charts/success_rate"] <= 1.0
        assert line["charts/success_rate"] == pytest.approx(line["charts/outcomes/success"])
        outcomes = [v for k, v in line.items() if k.startswith("charts/outcomes/")]
        assert sum(outcomes) == pytest.approx(1.0)
        assert line["charts/outcomes/crash_obstacle"] == 0.0  # every outcome, zeros included
        assert not any(k.startswith("outcomes/") for k in line)
    evaluated = [line for line in lines if "eval/success_rate" in line]
    assert evaluated
    for line in evaluated:
        outcomes = [v for k, v in line.items() if k.startswith("eval/outcomes/")]
        assert sum(outcomes) == pytest.approx(1.0)
        assert line["eval/success_rate"] == pytest.approx(line["eval/outcomes/success"])
    from uavspec.algos import load_policy

    assert load_policy(result.checkpoint).metadata["observation_layout"] == ["cos", "sin", "omega"]


def test_on_eval_receives_evaluations_and_false_stops_training(tmp_path: Path) -> None:
    calls: list[tuple[int, dict[str, float]]] = []

    def on_eval(step: int, metrics: dict[str, float]) -> bool:
        calls.append((step, metrics))
        return len(calls) < 2

    algo = AlgorithmSpec.model_validate(fast_config("ppo", eval_episodes=2))
    result = train(
        algo,
        make_pendulum,
        seed=0,
        logdir=tmp_path,
        total_timesteps=10_000,
        eval_every=256,
        on_eval=on_eval,
    )
    assert result.stopped_early
    assert [step for step, _ in calls] == [256, 512]
    assert result.final_metrics["global_step"] == 512
    assert calls[0][1]["eval/episode_length"] == 200.0
    assert calls[0][1]["eval/episodic_return"] < 0
    assert result.final_metrics["eval/episodic_return"] == calls[1][1]["eval/episodic_return"]
    assert result.checkpoint.is_file()


def test_a_run_shorter_than_eval_every_is_evaluated_once_at_its_end(tmp_path: Path) -> None:
    steps: list[int] = []
    algo = AlgorithmSpec.model_validate(fast_config("ppo", eval_episodes=2))
    result = train(
        algo,
        make_pendulum,
        seed=0,
        logdir=tmp_path,
        total_timesteps=512,
        eval_every=100_000,
        on_eval=lambda step, metrics: steps.append(step) is None,
    )
    assert steps == [512]
    assert "eval/episodic_return" in result.final_metrics


def test_nan_rewards_raise_divergence_error(tmp_path: Path) -> None:
    def poisoned(n: int, seed: int) -> VectorEnv:
        return TransformReward(make_pendulum(n, seed), lambda r: r * np.nan)

    with pytest.raises(DivergenceError, match=r"losses/.* is nan at step 128"):
        _run("ppo", tmp_path, make_env=poisoned)


def test_progress_bar_shows_the_finished_budget_and_the_mean_return(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _run("ppo", tmp_path / "quiet")
    assert capsys.readouterr().out == ""
    _run("ppo", tmp_path / "bar", progress=True)
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert re.search(r"\b512/512 steps\b", last), last  # fast_config("ppo"): 512 steps
    assert re.search(r"return -\d[\d,]*\.\d success -", last), last  # Pendulum: negative
