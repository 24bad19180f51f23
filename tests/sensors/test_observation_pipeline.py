"""The observation pipeline: layout, stacking, noise, dropout, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from sensor_scene import make_frame, make_scene

from uavspec.sensors import _pipeline
from uavspec.sensors._pipeline import ObservationPipeline, build_sensors, describe_layout
from uavspec.sensors.altitude import AltitudeConfig
from uavspec.sensors.previous_action import PreviousActionConfig
from uavspec.sensors.rays import RaysConfig
from uavspec.sensors.time_fraction import TimeFractionConfig


def frames(n: int, steps: int):
    """Frames whose altitude reading is ``(k + 1) / 10 + env / 100`` at step ``k``."""
    for k in range(steps):
        z = 1.0 + 30.0 * ((k + 1) / 10 + np.arange(n) / 100)
        yield make_frame(np.stack([np.zeros(n), np.zeros(n), z], axis=1), step=np.full(n, k))


def test_layout_names_and_slices() -> None:
    scene = make_scene()
    rays = RaysConfig(angles_deg=[0.0, 45.0], tags=["obstacle"])
    sensors = build_sensors(
        [AltitudeConfig(stack=3), PreviousActionConfig(name="act"), rays], scene
    )
    pipe = ObservationPipeline(sensors, 2, np.random.default_rng(0))
    assert pipe.size == 3 + 4 + 2 * 3
    names = [n for n, _ in pipe.layout]
    assert names == [
        "altitude.height@t-0", "altitude.height@t-1", "altitude.height@t-2",
        "act.vx", "act.vy", "act.vz", "act.yaw_rate",
        "rays.el+0.az+0", "rays.el+0.az+45",
    ]  # fmt: skip
    assert [(s.start, s.stop) for _, s in pipe.layout][-3:] == [(6, 7), (7, 10), (10, 13)]
    text = describe_layout(pipe.layout)
    assert "rays.el+0.az+45" in text and "13  total" in text


def test_unique_names_enforced() -> None:
    with pytest.raises(ValueError, match="unique"):
        build_sensors([AltitudeConfig(), AltitudeConfig()], make_scene())
    build_sensors([AltitudeConfig(), AltitudeConfig(name="baro")], make_scene())


def test_stacking_newest_first_and_reset_fills_history() -> None:
    n = 3
    pipe = ObservationPipeline(build_sensors([AltitudeConfig(stack=3)], make_scene()), n,
                               np.random.default_rng(0))  # fmt: skip
    fs = list(frames(n, 4))
    env = np.arange(n) / 100
    first = pipe.reset(fs[0], np.ones(n, dtype=bool))
    np.testing.assert_allclose(first, np.repeat((0.1 + env)[:, None], 3, axis=1), atol=1e-6)
    pipe.observe(fs[1])
    obs = pipe.observe(fs[2])
    np.testing.assert_allclose(obs, np.stack([0.3 + env, 0.2 + env, 0.1 + env], 1), atol=1e-6)
    # reset env 1 only, at the frame of step 3: its history is that reading three times
    obs = pipe.reset(fs[3], np.array([False, True, False]))
    expect = np.stack([0.3 + env, 0.2 + env, 0.1 + env], 1)
    expect[1] = 0.4 + env[1]
    np.testing.assert_allclose(obs, expect, atol=1e-6)
    assert obs.dtype == np.float32 and obs.shape == (n, pipe.size)


def test_noise_has_the_configured_std_in_normalised_units() -> None:
    n = 4000
    pipe = ObservationPipeline(build_sensors([AltitudeConfig(noise_std=0.05)], make_scene()), n,
                               np.random.default_rng(1))  # fmt: skip
    fr = make_frame(np.tile([0.0, 0.0, 16.0], (n, 1)))  # altitude (16 - 1) / 30 = 0.5
    err = pipe.observe(fr)[:, 0] - 0.5
    assert abs(err.mean()) < 0.004 and abs(err.std() - 0.05) < 0.003


def test_noisy_readings_stay_within_the_bounds_widened_by_the_noise() -> None:
    scene = make_scene()
    sensors = build_sensors([AltitudeConfig(noise_std=0.4), TimeFractionConfig()], scene)
    pipe = ObservationPipeline(sensors, 4, np.random.default_rng(3))
    np.testing.assert_allclose(pipe.low, [-1.0 - 5 * 0.4, 0.0])  # altitude [-1, 2], 5 std
    np.testing.assert_allclose(pipe.high, [2.0 + 5 * 0.4, 1.0])


def test_noisy_readings_beyond_the_widened_bounds_are_clipped(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(_pipeline, "NOISE_SIGMAS", 1.0)  # so that the clip acts often
    n = 4000
    sensors = build_sensors([AltitudeConfig(noise_std=0.4)], make_scene())
    pipe = ObservationPipeline(sensors, n, np.random.default_rng(3))
    assert (pipe.low[0], pipe.high[0]) == (np.float32(-1.4), np.float32(2.4))
    fr = make_frame(np.tile([0.0, 0.0, 1.0 + 30.0 * 1.9], (n, 1)))  # altitude 1.9
    obs = pipe.observe(fr)[:, 0]
    assert obs.max() == np.float32(2.4) and obs.min() >= np.float32(-1.4)
    # P(1.9 + N(0, 0.4) > 2.4) = P(Z > 1.25) = 0.106
    np.testing.assert_allclose((obs == np.float32(2.4)).mean(), 0.106, atol=0.02)


def test_dropout_replaces_elements_by_the_null_value() -> None:
    n = 2000
    cfg = RaysConfig(angles_deg=[0.0, 90.0], tags=["ground"], max_length=5.0, dropout=0.3)
    sensors = build_sensors([cfg, TimeFractionConfig(dropout=0.5)], make_scene())
    pipe = ObservationPipeline(sensors, n, np.random.default_rng(2))
    fr = make_frame(np.tile([0.0, 0.0, 3.0], (n, 1)), step=np.full(n, 50))
    clean = np.concatenate([s.read(fr) for s in sensors], axis=1)
    obs = pipe.observe(fr)
    null = np.concatenate([s.null_value() for s in sensors])
    changed = obs != clean
    np.testing.assert_array_equal(obs[changed], np.broadcast_to(null, obs.shape)[changed])
    # the horizontal rays miss, so they read [0, 1, 1], their null value: a dropout does not
    # show there; the time fraction (0.5) drops to 0 half of the time
    np.testing.assert_allclose(changed[:, -1].mean(), 0.5, atol=0.03)


def test_dropout_rate_per_element() -> None:
    n = 3000
    cfg = RaysConfig(angles_deg=[0.0], elevations_deg=[-90.0], tags=["ground"], max_length=5.0,
                     dropout=0.25)  # fmt: skip
    sensors = build_sensors([cfg], make_scene())
    pipe = ObservationPipeline(sensors, n, np.random.default_rng(3))
    fr = make_frame(np.tile([0.0, 0.0, 3.0], (n, 1)))
    obs = pipe.observe(fr)
    np.testing.assert_allclose(sensors[0].read(fr)[0], [1.0, 0.0, 0.4])
    dropped = obs != sensors[0].read(fr)
    np.testing.assert_allclose(dropped.mean(axis=0), 0.25, atol=0.025)
    np.testing.assert_array_equal(
        obs[dropped], np.broadcast_to([0.0, 1.0, 1.0], obs.shape)[dropped]
    )


def test_deterministic_from_the_generator() -> None:
    configs = [
        AltitudeConfig(noise_std=0.1, dropout=0.2, stack=2),
        TimeFractionConfig(noise_std=0.3),
    ]

    def run(seed: int) -> np.ndarray:
        pipe = ObservationPipeline(
            build_sensors(configs, make_scene()), 5, np.random.default_rng(seed)
        )
        fs = list(frames(5, 4))
        out = [pipe.reset(fs[0], np.ones(5, dtype=bool))]
        out += [pipe.observe(f) for f in fs[1:]]
        return np.stack(out)

    np.testing.assert_array_equal(run(4), run(4))
    assert not np.array_equal(run(4), run(5))


def test_scalar_noise_and_dropout_are_the_formula_before_per_env_levels() -> None:
    """``x + rng.normal(0, std)`` then dropout, drawn for all envs: a number in the config
    gives the same float32 numbers as before levels became per env."""
    sensors = build_sensors([AltitudeConfig(noise_std=0.05, dropout=0.2)], make_scene())
    frame = next(frames(64, 1))
    obs = ObservationPipeline(sensors, 64, np.random.default_rng(9)).reset(frame, np.ones(64, bool))
    rng = np.random.default_rng(9)
    expected = sensors[0].read(frame).astype(np.float32)
    expected = expected + rng.normal(0.0, 0.05, (64, 1)).astype(np.float32)
    expected = np.where(rng.random((64, 1)) < 0.2, sensors[0].null_value(), expected)
    np.testing.assert_array_equal(obs, expected)
    assert (obs == 0).any() and (obs != 0).any()


def test_levels_are_per_env() -> None:
    """A distribution leaves its levels to ``set_levels``: env 0 clean, env 1 noisy."""
    config = AltitudeConfig(noise_std={"dist": "uniform", "low": 0.0, "high": 0.1})
    sensors = build_sensors([config], make_scene())
    pipe = ObservationPipeline(sensors, 2, np.random.default_rng(0))
    pipe.set_levels(np.ones(2, bool), np.array([[0.0, 0.1]]), np.array([[0.0, 0.0]]))
    frame = next(frames(2, 1))
    obs = pipe.reset(frame, np.ones(2, bool))
    clean = sensors[0].read(frame)
    assert obs[0, 0] == clean[0, 0] and obs[1, 0] != clean[1, 0]


def test_a_noise_distribution_widens_the_bounds_by_its_largest_std() -> None:
    scene = make_scene()
    uniform = AltitudeConfig(noise_std={"dist": "uniform", "low": 0.0, "high": 0.1})
    choice = AltitudeConfig(name="b", noise_std={"dist": "choice", "values": [0.0, 0.3]})
    normal = AltitudeConfig(
        name="c", noise_std={"dist": "normal", "mean": 0.1, "std": 0.1, "low": 0}
    )
    pipe = ObservationPipeline(
        build_sensors([uniform, choice, normal], scene), 2, np.random.default_rng(0)
    )
    np.testing.assert_allclose(pipe.low, [-1.0 - 0.5, -1.0 - 1.5, -np.inf])
    np.testing.assert_allclose(pipe.high, [2.0 + 0.5, 2.0 + 1.5, np.inf])  # unclipped normal
