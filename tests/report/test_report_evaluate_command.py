"""``uavspec evaluate``: a checkpoint trained here for a few hundred steps, on matching and
non-matching specs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch
from gymnasium.vector import AutoresetMode, VectorEnv

from uavspec.algos import train
from uavspec.cli import main
from uavspec.commands.evaluate import check_compatible
from uavspec.envs.factory import make_vec_env
from uavspec.errors import CompatibilityError
from uavspec.spec.loader import load_spec

TINY = """\
name: tiny_evaluate
seed: 3
scenario:
  world: {shape: box, x: [-10, 10], y: [-10, 10], ceiling: 10}
  target: {spawn: {kind: fixed, position: [3, 0, 2]}, radius: 1.0}
  agents:
    - name: uav
      dynamics: {kind: point_mass, control: velocity, max_speed: 3.0}
      spawn: {kind: fixed, position: [0, 0, 2]}
sensors:
  - {kind: target_relative}
  - {kind: time_fraction}
rewards:
  terms:
    - {kind: approach_target, mode: progress, weight: 1.0}
    - {kind: time_penalty, weight: 0.01}
termination: {max_steps: 15}
algorithms:
  - {kind: ppo, num_envs: 2, num_steps: 32, num_minibatches: 2, update_epochs: 1,
     total_timesteps: 256, actor: {hidden: [8]}, critic: {hidden: [8]}}
"""


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """(spec file, checkpoint) of a PPO policy trained for 256 steps."""
    root = tmp_path_factory.mktemp("evaluate")
    spec_file = root / "tiny.yaml"
    spec_file.write_text(TINY)
    spec = load_spec(spec_file)

    def make_env(num_envs: int, seed: int) -> VectorEnv:
        return make_vec_env(spec, num_envs, seed=seed, autoreset_mode=AutoresetMode.SAME_STEP)

    result = train(spec.algorithms[0], make_env, seed=0, logdir=root / "run")
    return spec_file, result.checkpoint


def test_evaluate_prints_and_saves_the_table(
    trained: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    spec_file, checkpoint = trained
    outs = []
    for name in ("a.json", "b.json"):
        args = [str(checkpoint), str(spec_file), "--episodes", "6", "--num-envs", "3"]
        assert main(["evaluate", *args, "--seed", "5", "--json", str(tmp_path / name)]) == 0
        outs.append(json.loads((tmp_path / name).read_text()))
    record = outs[0]
    assert outs[1] == record  # deterministic policy, same seed
    assert record["episodes"] == 6 and len(record["returns"]) == 6
    assert sum(record["outcomes"].values()) == 6
    assert record["successes"] == record["outcomes"]["success"]
    assert record["scenario"] == "tiny_evaluate" and record["seed"] == 5
    assert record["deterministic"] is True
    printed = capsys.readouterr().out
    assert "Success rate, 95 % low" in printed and "Attempts (episodes)" in printed


def test_evaluate_rejects_a_spec_of_another_size(
    trained: tuple[Path, Path], capsys: pytest.CaptureFixture
) -> None:
    spec_file, checkpoint = trained
    extra = "--set=sensors=[{kind: target_relative}, {kind: time_fraction}, {kind: imu}]"
    assert main(["evaluate", str(checkpoint), str(spec_file), "--episodes", "2", extra]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [
        "uavspec: error: the checkpoint does not fit the spec: observation size 5 (checkpoint) "
        "vs 15 (spec), action size 4 (checkpoint) vs 4 (spec)",
        "checkpoint observation layout: target_relative.offset[0:3], "
        "target_relative.distance[3:4], time_fraction.fraction[4:5]",
        "spec observation layout: target_relative.offset[0:3], target_relative.distance[3:4], "
        "time_fraction.fraction[4:5], imu.velocity[5:8], imu.roll_pitch[8:10], "
        "imu.yaw_sin_cos[10:12], imu.angular_velocity[12:15]",
    ]


def test_check_compatible_names_sizes_and_layouts() -> None:
    check_compatible((4, 3), (4, 3))
    layout = [("target_relative", slice(0, 3)), ("time_fraction", slice(3, 4))]
    with pytest.raises(CompatibilityError) as info:
        check_compatible((4, 3), (7, 2), ["a", "('b', slice(1, 4, None))"], layout)
    assert str(info.value).splitlines() == [
        "the checkpoint does not fit the spec: observation size 4 (checkpoint) vs 7 (spec), "
        "action size 3 (checkpoint) vs 2 (spec)",
        "checkpoint observation layout: a, b[1:4]",
        "spec observation layout: target_relative[0:3], time_fraction[3:4]",
    ]


def _damaged(kind: str, checkpoint: Path, folder: Path) -> Path:
    path = folder / f"{kind}.pt"
    data = checkpoint.read_bytes()
    if kind == "truncated":
        path.write_bytes(data[: len(data) // 2])
    elif kind == "text":
        path.write_text("this is not a checkpoint\n")
    elif kind == "tensor":
        torch.save(torch.zeros(3), path)
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "foreign_dict":
        torch.save({"format": 1, "state_dict": {"w": torch.zeros(2)}}, path)
    else:  # a uavspec checkpoint whose actor weights do not fit its network
        payload = torch.load(checkpoint, weights_only=True)
        payload["modules"]["actor"] = {"w": torch.zeros(2)}
        torch.save(payload, path)
    return path


@pytest.mark.parametrize(
    ("kind", "message"),
    [
        ("truncated", "cannot be read (truncated, damaged or not a uavspec checkpoint)"),
        ("text", "cannot be read (truncated, damaged or not a uavspec checkpoint)"),
        ("empty", "cannot be read (truncated, damaged or not a uavspec checkpoint)"),
        ("tensor", "is not a uavspec checkpoint: it holds a Tensor, not a dict"),
        ("foreign_dict", "lacks algorithm, config, observation_size"),
        ("wrong_weights", "does not hold a policy uavspec can rebuild: RuntimeError"),
    ],
)
def test_evaluate_refuses_a_damaged_or_foreign_checkpoint_without_a_traceback(
    trained: tuple[Path, Path],
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    kind: str,
    message: str,
) -> None:
    spec_file, checkpoint = trained
    bad = _damaged(kind, checkpoint, tmp_path)
    assert main(["evaluate", str(bad), str(spec_file), "--episodes", "2"]) == 2
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    (line,) = err.strip().splitlines()
    assert line.startswith(f"uavspec: error: checkpoint {str(bad)!r}")
    assert message in line
