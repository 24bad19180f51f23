"""Per-episode domain randomisation in the batched simulator: per env, per reset, seeded."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from uavspec.algos.common.episodes import EpisodeTracker
from uavspec.envs.core import BatchedSim
from uavspec.envs.randomise import randomised
from uavspec.envs.summary import describe_spec
from uavspec.envs.vector import UavVectorEnv
from uavspec.spec.distributions import UniformDist
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

QUICKSTART = "specs/quickstart.yaml"
NOISE = {"dist": "uniform", "low": 0.0, "high": 0.1}
N = 6


def _spec(overrides: dict[str, Any]) -> Spec:
    return load_spec(QUICKSTART, overrides)


def _rollout(spec: Spec, seed: int, steps: int = 30) -> dict[str, list[np.ndarray]]:
    """Observations, targets and positions of a fixed-action rollout with partial resets."""
    sim = BatchedSim(spec, N, seed)
    out: dict[str, list[np.ndarray]] = {"obs": [sim.reset()], "target": [], "position": []}
    action = np.tile(np.linspace(-0.6, 0.6, sim.action_size), (N, 1))
    for t in range(steps):
        result = sim.step(action)
        out["obs"].append(result.observation)
        if t % 7 == 6:  # a partial reset every 7 steps
            mask = np.arange(N) % 2 == (t // 7) % 2
            out["obs"].append(sim.reset(mask))
        out["target"].append(sim.target.copy())
        out["position"].append(sim.dynamics.body(sim.state).position.copy())
    return out


def test_every_env_draws_its_own_value_at_each_reset() -> None:
    spec = _spec({"sensors.0.noise_std": NOISE})
    sim = BatchedSim(spec, N, 11)
    sim.reset()
    first = sim.randomised()["sensors.0.noise_std"]
    assert first.shape == (N,) and len(set(first.tolist())) == N
    assert first.min() >= 0.0 and first.max() <= 0.1
    np.testing.assert_array_equal(sim.pipeline.noise_std[0], first)
    mask = np.array([True, False, True, False, False, True])
    sim.reset(mask)
    second = sim.randomised()["sensors.0.noise_std"]
    np.testing.assert_array_equal(second[~mask], first[~mask])  # untouched envs keep theirs
    assert np.all(second[mask] != first[mask])
    np.testing.assert_array_equal(sim.pipeline.noise_std[0], second)
    again = BatchedSim(spec, N, 11)
    again.reset()
    np.testing.assert_array_equal(again.randomised()["sensors.0.noise_std"], first)
    other = BatchedSim(spec, N, 12)
    other.reset()
    assert not np.array_equal(other.randomised()["sensors.0.noise_std"], first)


def test_a_degenerate_distribution_gives_the_numbers_of_its_scalar() -> None:
    """The per-env path equals the scalar path bit for bit (and the scalar path is the old
    ``rng.normal(0, std)`` formula, see the pipeline test below)."""
    scalar = _rollout(_spec({"sensors.0.noise_std": 0.05, "sensors.0.dropout": 0.1}), 3)
    dist = _rollout(
        _spec(
            {
                "sensors.0.noise_std": {"dist": "uniform", "low": 0.05, "high": 0.05},
                "sensors.0.dropout": {"dist": "choice", "values": [0.1]},
            }
        ),
        3,
    )
    for key in scalar:
        for a, b in zip(scalar[key], dist[key], strict=True):
            np.testing.assert_array_equal(a, b)


def test_randomisation_moves_no_other_draw() -> None:
    """Spawns, targets, layouts and flight are those of the spec without randomisation, and
    adding a second randomised parameter leaves the first one's draws alone."""
    plain = _rollout(_spec({}), 5)
    noisy = _rollout(_spec({"sensors.0.noise_std": NOISE}), 5)
    for key in ("target", "position"):
        for a, b in zip(plain[key], noisy[key], strict=True):
            np.testing.assert_array_equal(a, b)
    assert not np.array_equal(plain["obs"][1], noisy["obs"][1])
    one = BatchedSim(_spec({"sensors.0.noise_std": NOISE}), N, 5)
    two = BatchedSim(
        _spec({"sensors.0.noise_std": NOISE, "scenario.wind.speed": {"dist": "choice",
                                                                     "values": [1, 2]}}),
        N,
        5,
    )  # fmt: skip
    for sim in (one, two):
        sim.reset()
        sim.reset(np.arange(N) < 3)
    np.testing.assert_array_equal(
        one.randomised()["sensors.0.noise_std"], two.randomised()["sensors.0.noise_std"]
    )


def test_each_env_is_corrupted_with_its_own_noise_level() -> None:
    """With fixed actions the flight ignores the observations: the noisy minus the clean
    reading of env i has the std env i drew (exactly 0 for an env that drew 0)."""
    noise = {"dist": "choice", "values": [0.0, 0.02, 0.08]}
    n = 30
    clean = BatchedSim(_spec({}), n, 2)
    noisy = BatchedSim(_spec({"sensors.0.noise_std": noise}), n, 2)
    first = clean.compiled.sensors[0].name
    parts = [where for name, where in clean.observation_layout if name.startswith(first + ".")]
    cols = slice(parts[0].start, parts[-1].stop)
    diffs = [noisy.reset()[:, cols] - clean.reset()[:, cols]]
    zero = np.zeros((n, clean.action_size))
    for _ in range(60):
        diffs.append(noisy.step(zero).observation[:, cols] - clean.step(zero).observation[:, cols])
    std = np.concatenate(diffs, axis=1).std(axis=1)
    drawn = noisy.randomised()["sensors.0.noise_std"]
    assert set(drawn.tolist()) == {0.0, 0.02, 0.08}
    np.testing.assert_array_equal(std[drawn == 0.0], 0.0)
    np.testing.assert_allclose(std[drawn > 0], drawn[drawn > 0], rtol=0.15)


def test_wind_mean_follows_the_drawn_speed_and_direction() -> None:
    spec = _spec(
        {
            "scenario.wind.constant": [0.5, 0.0, 0.0],
            "scenario.wind.speed": {"dist": "uniform", "low": 1.0, "high": 3.0},
            "scenario.wind.direction_deg": {"dist": "uniform", "low": -180, "high": 180},
            "scenario.wind.gust_std": {"dist": "choice", "values": [0.0, 0.5]},
        }
    )
    sim = BatchedSim(spec, N, 4)
    sim.reset()
    values = sim.randomised()
    speed, heading = (
        values["scenario.wind.speed"],
        np.deg2rad(values["scenario.wind.direction_deg"]),
    )
    expected = np.stack([0.5 + speed * np.cos(heading), speed * np.sin(heading), np.zeros(N)], 1)
    np.testing.assert_allclose(sim.wind.mean, expected, rtol=1e-12)
    np.testing.assert_array_equal(sim.wind.gust_std, values["scenario.wind.gust_std"])
    calm = values["scenario.wind.gust_std"] == 0.0
    assert calm.any() and (~calm).any()
    np.testing.assert_array_equal(sim.gust[calm], 0.0)  # a calm env starts without gusts
    assert np.all(sim.gust[~calm] != 0.0)


def test_vector_env_logs_the_ending_episodes_values_and_the_tracker_averages_them() -> None:
    spec = _spec({"sensors.0.noise_std": NOISE, "termination.max_steps": 3})
    env = UavVectorEnv(spec, 4, seed=0, autoreset_mode="SameStep")
    _, info = env.reset()
    drawn = info["randomised"]["sensors.0.noise_std"]
    tracker = EpisodeTracker(4)
    for _ in range(3):
        _, reward, terminated, truncated, infos = env.step(np.zeros((4, env.sim.action_size)))
        tracker.step(reward, terminated | truncated, infos)
    np.testing.assert_array_equal(infos["episode"]["randomised"]["sensors.0.noise_std"], drawn)
    assert not np.array_equal(env.sim.randomised()["sensors.0.noise_std"], drawn)  # redrawn
    metrics = tracker.pop_metrics()
    assert metrics["randomised/sensors.0.noise_std"] == pytest.approx(drawn.mean(), rel=1e-12)


def test_validate_summary_lists_randomised_parameters() -> None:
    spec = _spec({"sensors.0.noise_std": NOISE, "scenario.wind.gust_std": {"dist": "normal",
                  "mean": 0.5, "std": 0.2, "low": 0.0}})  # fmt: skip
    assert randomised(spec) == [
        ("scenario.wind.gust_std", spec.scenario.wind.gust_std),
        ("sensors.0.noise_std", UniformDist(low=0.0, high=0.1)),
    ]
    text = describe_spec(spec)
    assert "  sensors.0.noise_std ~ uniform[0, 0.1]" in text.splitlines()
    assert "  scenario.wind.gust_std ~ normal(mean 0.5, std 0.2) clipped to [0, inf]" in text
    assert "randomised per episode: none" in describe_spec(_spec({}))
    study = describe_spec(load_spec("specs/sujecki2026/noise_dr.yaml")).splitlines()
    at = study.index("  stage 'trees':")
    assert study[at + 1] == "    sensors.0.noise_std ~ uniform[0, 0.08]"


def test_airframe_factors_are_drawn_into_the_quadrotor_state() -> None:
    spec = _spec(
        {
            "scenario.agents.0.mass_scale": {"dist": "uniform", "low": 0.8, "high": 1.2},
            "scenario.agents.0.thrust_scale": {"dist": "choice", "values": [0.9, 1.1]},
        }
    )
    sim = BatchedSim(spec, N, 8)
    sim.reset()
    values = sim.randomised()
    scale = np.stack(
        [values["scenario.agents.0.mass_scale"], values["scenario.agents.0.thrust_scale"]], 1
    )
    np.testing.assert_array_equal(sim.state["plant_scale"], scale)
    assert len(set(scale[:, 0].tolist())) == N and set(scale[:, 1].tolist()) <= {0.9, 1.1}
    mask = np.arange(N) < 2
    sim.reset(mask)
    assert np.all(sim.state["plant_scale"][mask, 0] != scale[mask, 0])
    np.testing.assert_array_equal(sim.state["plant_scale"][~mask], scale[~mask])


def test_fixed_obstacle_sizes_are_drawn_per_env() -> None:
    radius = {"dist": "uniform", "low": 0.3, "high": 1.0}
    fixed = [
        {"kind": "cylinder", "position": [8, 3], "radius": radius, "height": 5},
        {"kind": "box", "center": [0, 10, 2], "size": [1, {"dist": "choice", "values": [2, 4]}, 3]},
        {"kind": "sphere", "center": [-5, -5, 4], "radius": 0.7},
    ]
    sim = BatchedSim(_spec({"scenario.obstacles.fixed": fixed}), N, 1)
    sim.reset()
    values = sim.randomised()
    assert sorted(values) == [
        "scenario.obstacles.fixed.0.radius",
        "scenario.obstacles.fixed.1.size.1",
    ]
    cyl, box, sph = (
        sim.obstacles.cylinders[:, 0].copy(),
        sim.obstacles.boxes[:, 0],
        sim.obstacles.spheres[:, 0],
    )
    np.testing.assert_array_equal(cyl[:, 2], values["scenario.obstacles.fixed.0.radius"])
    np.testing.assert_array_equal(cyl[:, [0, 1, 3]], np.tile([8.0, 3.0, 5.0], (N, 1)))
    np.testing.assert_array_equal(box[:, 4], 0.5 * values["scenario.obstacles.fixed.1.size.1"])
    np.testing.assert_array_equal(box[:, [3, 5]], np.tile([0.5, 1.5], (N, 1)))
    np.testing.assert_array_equal(sph[:, 3], np.full(N, 0.7))
    assert len(set(cyl[:, 2].tolist())) == N
    mask = np.arange(N) >= 3
    sim.reset(mask)
    after = sim.obstacles.cylinders[:, 0, 2]
    np.testing.assert_array_equal(after[~mask], cyl[~mask, 2])
    assert np.all(after[mask] != cyl[mask, 2])


def test_box_yaw_is_drawn_per_env_and_trees_keep_clear_of_it() -> None:
    """A box's ``yaw_deg`` as a distribution: each env's box turns by its own draw (its cos and
    sin columns), and random trees keep ``min_spacing`` from the box at that yaw (they are laid
    out around the square that holds the box at every yaw)."""
    yaw = {"dist": "uniform", "low": -90.0, "high": 90.0}
    fixed = [
        {"kind": "box", "name": "wall", "center": [0, 0, 2], "size": [12, 1, 4], "yaw_deg": yaw}
    ]
    spec = _spec({"scenario.obstacles.fixed": fixed, "scenario.obstacles.count": 12,
                  "scenario.obstacles.min_spacing": 1.0})  # fmt: skip
    sim = BatchedSim(spec, N, 3)
    sim.reset()
    drawn = np.deg2rad(sim.randomised()["scenario.obstacles.fixed.0.yaw_deg"])
    assert len(set(drawn.tolist())) == N and np.all(np.abs(drawn) <= np.pi / 2)
    box = sim.obstacles.boxes[:, 0]
    np.testing.assert_array_equal(box[:, 6:8], np.stack([np.cos(drawn), np.sin(drawn)], 1))
    np.testing.assert_array_equal(box[:, :6], np.tile([0.0, 0.0, 2.0, 6.0, 0.5, 2.0], (N, 1)))
    trees, mask = sim.obstacles.cylinders, sim.obstacles.cylinder_mask
    assert mask.sum() >= N  # trees were placed
    ex, ey = trees[..., 0], trees[..., 1]
    c, s = box[:, 6:7], box[:, 7:8]
    qx = np.maximum(np.abs(c * ex + s * ey) - 6.0, 0.0)
    qy = np.maximum(np.abs(c * ey - s * ex) - 0.5, 0.0)
    assert np.all((np.hypot(qx, qy) - trees[..., 2])[mask] >= 1.0)
    first = box[:, 6:8].copy()
    reset = np.arange(N) < 2
    sim.reset(reset)
    np.testing.assert_array_equal(sim.obstacles.boxes[~reset, 0, 6:8], first[~reset])
    assert np.all(sim.obstacles.boxes[reset, 0, 6] != first[reset, 0])
