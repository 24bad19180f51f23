"""Every registered dynamics model, in every control mode: batching is exact and pure."""

from __future__ import annotations

from typing import Any, get_args

import numpy as np
import pytest

from uavspec.sim.dynamics import DYNAMICS, Dynamics


def cases() -> list[tuple[str, str | None]]:
    out: list[tuple[str, str | None]] = []
    for kind, cls in DYNAMICS.items():
        field = cls.Config.model_fields.get("control")
        modes = get_args(field.annotation) if field is not None else (None,)
        out += [(kind, mode) for mode in modes]
    return out


def build(kind: str, mode: str | None) -> Dynamics[Any]:
    cls = DYNAMICS.get(kind)
    options = {} if mode is None else {"control": mode}
    return cls(cls.Config(**options))


def rollout(
    model: Dynamics[Any], n: int, seed: int, steps: int = 12
) -> list[dict[str, np.ndarray]]:
    rng = np.random.default_rng(seed)
    position = rng.uniform(-5, 5, (n, 3)) + np.array([0.0, 0.0, 20.0])
    state = model.initial_state(position, rng.uniform(-3, 3, n))
    actions = rng.uniform(-1, 1, (steps, n, len(model.action_names)))
    winds = rng.normal(0, 2, (steps, n, 3))
    out = []
    for action, wind in zip(actions, winds, strict=True):
        state = model.step(state, action, wind, 0.02)
        out.append(state)
    return out


@pytest.mark.parametrize(("kind", "mode"), cases())
def test_batched_equals_one_by_one(kind: str, mode: str | None) -> None:
    model = build(kind, mode)
    n = 7
    rng = np.random.default_rng(11)
    state = model.initial_state(rng.uniform(-5, 5, (n, 3)), rng.uniform(-3, 3, n))
    singles = [{k: v[i : i + 1] for k, v in state.items()} for i in range(n)]
    for _ in range(12):
        action = rng.uniform(-1, 1, (n, len(model.action_names)))
        wind = rng.normal(0, 2, (n, 3))
        state = model.step(state, action, wind, 0.02)
        singles = [
            model.step(s, action[i : i + 1], wind[i : i + 1], 0.02) for i, s in enumerate(singles)
        ]
    for key, value in state.items():
        stacked = np.concatenate([s[key] for s in singles])
        np.testing.assert_array_equal(value, stacked, err_msg=key)


@pytest.mark.parametrize(("kind", "mode"), cases())
def test_deterministic_and_well_formed(kind: str, mode: str | None) -> None:
    model = build(kind, mode)
    a, b = rollout(model, 5, seed=3), rollout(model, 5, seed=3)
    for sa, sb in zip(a, b, strict=True):
        assert sa.keys() == sb.keys()
        for key in sa:
            np.testing.assert_array_equal(sa[key], sb[key], err_msg=key)
            assert sa[key].shape[0] == 5 and np.all(np.isfinite(sa[key]))
    body = model.body(a[-1])
    assert body.position.shape == (5, 3) and body.velocity.shape == (5, 3)
    assert body.attitude.shape == (5, 4) and body.angular_velocity.shape == (5, 3)
    np.testing.assert_allclose(np.linalg.norm(body.attitude, axis=1), np.ones(5), atol=1e-12)
    assert len(model.action_names) == len(set(model.action_names))
    assert model.collision_radius > 0


@pytest.mark.parametrize(("kind", "mode"), cases())
def test_initial_state_is_at_rest_or_in_level_flight(kind: str, mode: str | None) -> None:
    model = build(kind, mode)
    position = np.array([[1.0, 2.0, 3.0], [-4.0, 5.0, 6.0]])
    body = model.body(model.initial_state(position, np.array([0.5, -1.0])))
    np.testing.assert_array_equal(body.position, position)
    np.testing.assert_array_equal(body.angular_velocity, np.zeros((2, 3)))
    if not model.starts_at_rest:  # aircraft: level flight along the heading
        speed = np.linalg.norm(body.velocity, axis=1)
        assert np.all(speed > 0) and np.all(body.velocity[:, 2] == 0)
        heading = np.arctan2(body.velocity[:, 1], body.velocity[:, 0])
        np.testing.assert_allclose(heading, [0.5, -1.0], atol=1e-12)
        return
    np.testing.assert_array_equal(body.velocity, np.zeros((2, 3)))
