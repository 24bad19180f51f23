"""The game coordinator's game budget (``total_games``), its per-game log, and stochastic
evaluation games of a checkpoint."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from uavspec.algos import train
from uavspec.algos.independent.config import IndependentConfig
from uavspec.envs.multi_vector import GameVectorEnv
from uavspec.spec.loader import load_spec
from uavspec.study.game_scenarios import evaluate_games

ROOT = Path(__file__).resolve().parents[2]
NET = {"hidden": [16, 16]}
PPO = {"kind": "ppo", "num_steps": 16, "num_minibatches": 2, "update_epochs": 1,
       "actor": NET, "critic": NET}  # fmt: skip


@pytest.fixture(scope="module")
def spec() -> Any:
    # Short games, so that a small budget finishes many of them.
    return load_spec(ROOT / "specs" / "pursuit_1v1.yaml", {"termination.max_steps": 20})


def _train(spec: Any, tmp_path: Path, **config: Any) -> Any:
    roles = {"pursuer": {"agents": ["pursuer"], "algorithm": PPO},
             "evader": {"agents": ["evader"], "algorithm": PPO}}  # fmt: skip
    return train(
        IndependentConfig(num_envs=4, roles=roles, **config),
        lambda n, s: GameVectorEnv(spec, n, seed=s),
        seed=1,
        logdir=tmp_path,
    )


def test_training_stops_once_total_games_have_finished_and_logs_each_game(
    spec: Any, tmp_path: Path
) -> None:
    result = _train(spec, tmp_path, total_games=10, total_timesteps=100_000)
    lines = [json.loads(s) for s in (tmp_path / "games.jsonl").read_text().splitlines()]
    assert 10 <= len(lines) < 10 + 4  # the step that finished the 10th game, at most 3 more
    assert [line["game"] for line in lines] == list(range(len(lines)))
    assert result.final_metrics["global_step"] < 100_000
    # 4 games at a time of at most 20 decisions: the 10th has finished by step 3 x 20 x 4
    assert lines[-1]["step"] <= 3 * 20 * 4
    for line in lines:
        assert set(line["returns"]) == {"pursuer", "evader"}
        assert 1 <= line["length"] <= 20
        assert line["winner"] in ("pursuers", "evaders", "tie", "")


def test_the_logged_returns_are_the_sums_of_each_games_rewards(spec: Any, tmp_path: Path) -> None:
    from uavspec.algos.independent.trainer import Trainer

    result = _train(spec, tmp_path / "run", total_games=1, total_timesteps=100_000)
    assert (tmp_path / "run" / "metrics.jsonl").read_text()  # the last step is logged
    assert result.final_metrics["global_step"] > 0
    # The counting itself, on hand-made steps of 2 games: game 1 ends at step 2, game 0 at 3.
    trainer = object.__new__(Trainer)
    trainer.env = type("Env", (), {"agents": ["pursuer", "evader"], "num_envs": 2})()
    trainer.game_returns, trainer.game_lengths = np.zeros((2, 2)), np.zeros(2, np.int64)
    trainer.finished_games, trainer.global_step, trainer.game_terms = [], 0, {}
    trainer.games_log = (tmp_path / "games.jsonl").open("w")
    steps = [([1.0, 2.0], [10.0, 20.0], [False, False]),
             ([1.0, 2.0], [10.0, 20.0], [False, True]),
             ([1.0, 5.0], [10.0, 50.0], [True, False])]  # fmt: skip
    for pursuer, evader, done in steps:
        trainer.global_step += 2
        game = {"done": np.array(done), "winner": np.array(["tie", "evaders"], dtype=object),
                "outcome": np.array(["escape", "escape"], dtype=object)}  # fmt: skip
        terms = {"pursuer": {"reward_terms": {"speed": np.array(pursuer) / 2}}, "evader": {}}
        rewards = {"pursuer": np.array(pursuer), "evader": np.array(evader)}
        trainer._count_games(rewards, {"game": game, **terms})
    trainer.games_log.close()
    lines = [json.loads(s) for s in (tmp_path / "games.jsonl").read_text().splitlines()]
    assert lines[0] == {"game": 0, "step": 4, "outcome": "escape", "winner": "evaders",
                        "length": 2, "returns": {"pursuer": 4.0, "evader": 40.0},
                        "terms": {"pursuer": {"speed": 2.0}, "evader": {}}}  # fmt: skip
    assert lines[1]["returns"] == {"pursuer": 3.0, "evader": 30.0} and lines[1]["length"] == 3
    assert lines[1]["terms"]["pursuer"] == {"speed": 1.5}
    assert trainer.game_returns[1].tolist() == [5.0, 50.0]  # the next game of env 1 began


def test_without_a_game_budget_the_step_budget_stops_training(spec: Any, tmp_path: Path) -> None:
    result = _train(spec, tmp_path, total_timesteps=256)
    assert result.final_metrics["global_step"] == 256


def _uniform_members(env: GameVectorEnv, seed: int) -> list[Any]:
    from uavspec.algos.independent.members import Fixed

    class Noisy:
        needs_view = False

        def __init__(self) -> None:
            self.rng = np.random.default_rng(seed)

        def act(self, obs: np.ndarray, deterministic: bool = True, view: Any = None) -> Any:
            if deterministic:
                return np.zeros((obs.shape[0], 4), np.float32)
            return self.rng.uniform(-1, 1, (obs.shape[0], 4)).astype(np.float32)

    return [Fixed(a, (a,), {a: Noisy()}) for a in env.agents]


def test_stochastic_evaluation_games_differ_from_batch_to_batch(spec: Any) -> None:
    fixed = load_spec(
        ROOT / "specs" / "pursuit_1v1.yaml",
        {"scenario.agents.pursuer.spawn": {"kind": "fixed", "position": [-12, -12, 4]},
         "scenario.agents.evader.spawn": {"kind": "fixed", "position": [12, 12, 4]},
         "termination.max_steps": 30},
    )  # fmt: skip
    sampled = evaluate_games(
        fixed, _uniform_members, episodes=8, seed=5, num_envs=2, deterministic=False
    )
    mean = evaluate_games(fixed, _uniform_members, episodes=8, seed=5, num_envs=2)
    assert sampled["deterministic"] is False and mean["deterministic"] is True
    # mean actions from a fixed start: every game the same length; sampled ones: not
    assert mean["mean_length"] == 30
    again = evaluate_games(
        fixed, _uniform_members, episodes=8, seed=5, num_envs=2, deterministic=False
    )
    assert again == sampled  # seeded
    assert sampled["returns_by_role"] != mean["returns_by_role"]
