"""``uavspec train``: picking the algorithm, and a short end-to-end run on a tiny spec."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from uavspec.cli import main
from uavspec.commands.train import pick_algorithm
from uavspec.errors import UavspecError
from uavspec.spec.models import AlgorithmSpec

ALGOS = [AlgorithmSpec(kind="ppo"), AlgorithmSpec(kind="sac", name="sac_fast")]

TINY = """\
name: tiny_train
seed: 1
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [5, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, mass: 1.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
sensors:
  - kind: time_fraction
rewards:
  terms:
    - kind: time_penalty
      weight: 0.01
termination: {max_steps: 20}
algorithms:
  - kind: ppo
    num_envs: 2
    num_steps: 32
    num_minibatches: 2
    update_epochs: 1
  - kind: reinforce
    name: reinforce_small
    num_envs: 2
"""


def test_pick_by_label() -> None:
    assert pick_algorithm(ALGOS, "ppo") is ALGOS[0]
    assert pick_algorithm(ALGOS, "sac_fast") is ALGOS[1]
    assert pick_algorithm(ALGOS[:1], None) is ALGOS[0]


def test_pick_miss_suggests_a_close_label() -> None:
    with pytest.raises(UavspecError, match="did you mean 'sac_fast'"):
        pick_algorithm(ALGOS, "sac_fats")
    with pytest.raises(UavspecError, match="--algo is needed"):
        pick_algorithm(ALGOS, None)
    with pytest.raises(UavspecError, match="no `algorithms`"):
        pick_algorithm([], "ppo")


def test_train_command_runs_and_a_miss_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "tiny.yaml"
    spec.write_text(TINY)
    out = tmp_path / "run"
    argv = ["train", str(spec), "--algo", "ppo", "--timesteps", "128", "--out", str(out)]
    assert main([*argv, "--seed", "4", "--no-progress"]) == 0
    assert "checkpoint" in capsys.readouterr().out
    lines = [json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines()]
    assert lines[-1]["step"] == 128
    assert "charts/episodic_return" in lines[-1]
    assert main(["train", str(spec), "--algo", "reinforce_smal", "--no-progress"]) == 2
    assert "did you mean 'reinforce_small'" in capsys.readouterr().err
