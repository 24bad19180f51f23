"""The fleet observation: the own frame (blue's view of a turned world is red's), feature
bounds and action masks that follow the rules (re-derived here unit by unit)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

import numpy as np
import pytest

from uavspec.fleet import sim
from uavspec.fleet._tables import wrap
from uavspec.fleet.config import FleetGame
from uavspec.fleet.observe import ENTITY_FEATURES, SCALAR_FEATURES, observe, sample_commands
from uavspec.fleet.types import ATTACK, FIGHTER, FIGHTER_ACTIONS, SHIP_ACTIONS, FleetState
from uavspec.sim import _jit

GAME = FleetGame()

US = GAME.side.units


@pytest.fixture(autouse=True, params=_jit.BACKENDS)
def backend(request: pytest.FixtureRequest) -> Iterator[str]:
    """Every test on the compiled kernels and on the numpy reference."""
    with _jit.use_backend(request.param):
        yield request.param


@pytest.fixture(scope="module")
def states() -> list[FleetState]:
    """States of 8 random games every 10 decision steps (kills and missiles among them)."""
    rng = np.random.default_rng(5)
    s = sim.initial(GAME, 8, rng)
    out = []
    for step in range(60):
        seen = sim.detected(GAME, s)
        red, blue = (sample_commands(observe(GAME, s, k, seen), rng) for k in (0, 1))
        s, _ = sim.transition(GAME, s, red, blue, rng)
        if step % 10 == 9:
            out.append(s)
    assert (~out[-1].alive).any() and any(x.m_active.any() for x in out)
    return out


def turned(s: FleetState) -> FleetState:
    """The same games with the sides swapped and the world turned by 180°."""
    swap = np.r_[US : 2 * US, 0:US]
    unit = lambda a: a[:, swap]  # noqa: E731
    index = lambda a: np.where(a >= 0, (a + US) % (2 * US), a)  # noqa: E731
    return replace(
        s,
        **{k: unit(getattr(s, k)) for k in ("speed", "alive", "hits", "mode", "ammo", "decoys")},
        **{k: unit(getattr(s, k)) for k in ("cooldown", "decoy_time")},
        x=-unit(s.x),
        y=-unit(s.y),
        heading=wrap(unit(s.heading) + np.pi),
        order_heading=wrap(unit(s.order_heading) + np.pi),
        target=index(unit(s.target)),
        m_x=-s.m_x,
        m_y=-s.m_y,
        m_target=index(s.m_target),
        m_shooter=index(s.m_shooter),
        score=s.score[:, ::-1].copy(),
        winner=np.where(s.winner < 2, np.where(s.winner >= 0, 1 - s.winner, -1), 2),
    )


def test_blue_sees_a_turned_world_as_red_sees_the_world(states: list[FleetState]) -> None:
    for s in states:
        red = observe(GAME, s, 0, sim.detected(GAME, s))
        t = turned(s)
        blue = observe(GAME, t, 1, sim.detected(GAME, t))
        for name in red._fields:
            np.testing.assert_allclose(
                getattr(blue, name), getattr(red, name), atol=1e-5, err_msg=name
            )


def test_shapes_and_bounds(states: list[FleetState]) -> None:
    for s in states:
        for side in (0, 1):
            obs = observe(GAME, s, side, sim.detected(GAME, s))
            assert obs.entities.shape == (8, 2 * US, ENTITY_FEATURES)
            assert obs.scalars.shape == (8, SCALAR_FEATURES)
            assert obs.entities.dtype == obs.scalars.dtype == np.float32
            assert np.abs(obs.entities).max() <= 1 and np.abs(obs.scalars).max() <= 1
            assert (obs.entities[~obs.entity_mask] == 0).all()
            own = obs.entities[:, :US]
            np.testing.assert_array_equal(own[..., 7] == 1, obs.entity_mask[:, :US])  # "own"


def _rules(s: FleetState, g: int, side: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit and target masks of game g, side ``side``, re-derived one unit at a time."""
    kind, role = s.kind[:US], s.role[:US]
    me = lambda i: side * US + i  # noqa: E731
    foe = lambda j: (1 - side) * US + j  # noqa: E731

    def seen(j: int) -> bool:
        if not s.alive[g, foe(j)]:
            return False
        for i in range(US):
            rng = GAME.fighter.detect_range if kind[i] == FIGHTER else GAME.ship.detect_range
            d = np.hypot(s.x[g, me(i)] - s.x[g, foe(j)], s.y[g, me(i)] - s.y[g, foe(j)])
            if s.alive[g, me(i)] and d <= rng:
                return True
        return False

    targets = np.zeros((US, US), bool)
    units = np.zeros((12, US), bool)
    units[0] = True
    for i in range(US):
        alive = s.alive[g, me(i)]
        if kind[i] == FIGHTER:
            units[list(FIGHTER_ACTIONS), i] = alive
            for j in range(US):
                wants_ship = role[i] == 3
                fits = (kind[j] != FIGHTER) if wants_ship else (kind[j] == FIGHTER)
                targets[i, j] = alive and s.ammo[g, me(i)] > 0 and fits and seen(j)
            units[ATTACK, i] = targets[i].any()
        else:
            units[list(SHIP_ACTIONS), i] = alive
    return units, targets


def test_masks_follow_the_rules(states: list[FleetState]) -> None:
    for s in states[::2]:
        for side in (0, 1):
            obs = observe(GAME, s, side, sim.detected(GAME, s))
            for g in range(8):
                units, targets = _rules(s, g, side)
                np.testing.assert_array_equal(obs.unit_mask[g], units)
                np.testing.assert_array_equal(obs.target_mask[g], targets)
            np.testing.assert_array_equal(obs.type_mask[:, 1:], obs.unit_mask[:, 1:].any(axis=2))
            assert obs.type_mask[:, 0].all()
    assert obs.type_mask[:, ATTACK].any()


def test_every_allowed_command_is_carried_out(states: list[FleetState]) -> None:
    rng = np.random.default_rng(0)
    for s in states:
        for side in (0, 1):
            obs = observe(GAME, s, side, sim.detected(GAME, s))
            for _ in range(5):
                c = sample_commands(obs, rng)
                none = np.zeros_like(c)
                after = sim.command(GAME, s, *((c, none) if side == 0 else (none, c)))
                rows = np.flatnonzero(c[:, 0] > 0)
                u = side * US + c[rows, 1]
                np.testing.assert_array_equal(after.mode[rows, u], c[rows, 0])
                attack = c[rows, 0] == ATTACK
                np.testing.assert_array_equal(
                    after.target[rows[attack], u[attack]], (1 - side) * US + c[rows[attack], 2]
                )
