"""The fleet simulator: known-answer kinematics, missiles, hits, score and end, the rules of
commands, frozen games, determinism and batched games equal to single ones."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import fields

import numpy as np
import pytest
from fleet_states import BLUE, RED_AA, RED_AS, U_SIDE, cmd, none, still, sure_game

from uavspec.fleet import sim
from uavspec.fleet._tables import AA, AS, SAM, tables
from uavspec.fleet._weapons import kill_probability
from uavspec.fleet.config import FleetGame
from uavspec.fleet.observe import observe, sample_commands
from uavspec.fleet.types import ATTACK, MACRO_ACTIONS, PATROL, FleetState
from uavspec.sim import _jit

A = {name: code for code, name in enumerate(MACRO_ACTIONS)}
GAME = FleetGame()
RNG = np.random.default_rng


@pytest.fixture(autouse=True, params=_jit.BACKENDS)
def backend(request: pytest.FixtureRequest) -> Iterator[str]:
    """Every test on the compiled kernels and on the numpy reference."""
    with _jit.use_backend(request.param):
        yield request.param


SHARED = ("kind", "role", "side")


def assert_states_equal(a: FleetState, b: FleetState, rows: slice | None = None) -> None:
    """Every array of ``a`` equals ``b``'s (games ``rows`` of ``b`` if given)."""
    for f in fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if rows is not None and f.name not in SHARED:
            y = y[rows]
        np.testing.assert_array_equal(x, y, err_msg=f.name)


def games(s: FleetState, rows: slice) -> FleetState:
    """Games ``rows`` of ``s``."""
    return FleetState(
        **{
            f.name: getattr(s, f.name)[rows] if f.name not in SHARED else getattr(s, f.name)
            for f in fields(s)
        }
    )


def test_initial_mirrors_the_sides_and_fills_the_stores() -> None:
    s = sim.initial(GAME, 2000, RNG(0))
    red, blue = slice(0, U_SIDE), slice(U_SIDE, 2 * U_SIDE)
    assert (s.x[:, red] < 0).mean() > 0.95 and (s.x[:, blue] > 0).mean() > 0.95
    # mirror images in distribution: blue's positions turned by 180 degrees match red's
    np.testing.assert_allclose(s.x[:, red].mean(0), -s.x[:, blue].mean(0), atol=600)
    np.testing.assert_allclose(np.abs(s.y[:, red]).mean(0), np.abs(s.y[:, blue]).mean(0), rtol=0.05)
    np.testing.assert_array_equal(s.ammo[0, :U_SIDE], [8, 16, 16, 4, 4, 4, 4, 2, 2, 2, 2])
    assert (s.mode[:, 3:U_SIDE] == PATROL).all() and (s.speed[:, 0] == 7.5).all()
    assert (s.speed[:, 3:U_SIDE] == GAME.fighter.speed_low).all()


def test_accelerate_gains_one_speed_step_and_flies_straight() -> None:
    s = still(GAME, {RED_AA: (-50_000.0, 0.0, 90.0)})
    s.speed[0, RED_AA] = GAME.fighter.speed_low
    s1, _ = sim.transition(GAME, s, cmd(A["accelerate"], RED_AA), none(), RNG(0))
    v = GAME.fighter.speed_low + GAME.fighter.speed_step
    assert s1.speed[0, RED_AA] == v and s1.mode[0, RED_AA] == A["accelerate"]
    assert s1.heading[0, RED_AA] == pytest.approx(np.pi / 2)
    assert s1.y[0, RED_AA] == pytest.approx(v * GAME.decision_interval)
    s2, _ = sim.transition(GAME, s1, cmd(A["decelerate"], RED_AA), none(), RNG(0))
    assert s2.speed[0, RED_AA] == GAME.fighter.speed_low
    s2.speed[0, RED_AA] = GAME.fighter.speed_max - 1.0
    s3, _ = sim.transition(GAME, s2, cmd(A["accelerate"], RED_AA), none(), RNG(0))
    assert s3.speed[0, RED_AA] == GAME.fighter.speed_max  # clipped


def test_turns_are_limited_to_the_turn_rate() -> None:
    # attack a fighter straight behind: the fighter turns 6 deg/s for the whole 20 s
    s = still(GAME, {RED_AA: (-30_000.0, 0.0, 0.0), BLUE + 3: (-60_000.0, 0.0, 0.0)})
    s.speed[0, RED_AA] = 200.0
    s.cooldown[0, RED_AA] = 1e6  # it may not fire
    s1, _ = sim.transition(GAME, s, cmd(ATTACK, RED_AA, 3), none(), RNG(0))
    turned = np.rad2deg(abs(s1.heading[0, RED_AA]))
    assert turned == pytest.approx(GAME.fighter.turn_rate_deg * GAME.decision_interval)
    # a ship turns toward its ordered heading at 1 deg/s: 20 of the 30 degrees in one step
    s2, _ = sim.transition(GAME, s, cmd(A["ship_turn_left"], 0), none(), RNG(0))
    assert np.rad2deg(s2.order_heading[0, 0]) == pytest.approx(30.0)
    assert np.rad2deg(s2.heading[0, 0]) == pytest.approx(20.0)


def test_kill_probability_at_known_range_and_aspect() -> None:
    t = tables(GAME)
    weapon = np.array([AA, AA, AA, AS, SAM])
    d = np.array([0.0, 20_000.0, 40_000.0, 30_000.0, 25_000.0])
    angle = np.array([0.0, np.pi / 2, np.pi, np.pi, 0.0])
    expected = [
        0.8,
        0.8 * (1 - 0.6 * 0.25) * 0.85,
        0.8 * 0.4 * 0.7,
        0.7 * (1 - 0.4 * 0.25),
        0.6 * 0.3,
    ]
    np.testing.assert_allclose(kill_probability(t, weapon, d, angle), expected)


def test_a_missile_at_range_d_impacts_after_d_over_speed() -> None:
    game = sure_game()
    # red's AA fighter attacks a still blue fighter 30 km away: it fires in the first
    # substep (t = 5 s), the missile flies 30 s and hits at t = 35 s, in the second step
    s = still(game, {RED_AA: (-15_000.0, 0.0, 0.0), BLUE + 3: (15_000.0, 0.0, 180.0)})
    s1, e1 = sim.transition(game, s, cmd(ATTACK, RED_AA, 3), none(), RNG(0))
    assert e1.missiles_fired.tolist() == [[1, 0]] and s1.ammo[0, RED_AA] == 3
    slot = np.flatnonzero(s1.m_active[0])
    assert slot.size == 1 and s1.m_time[0, slot[0]] == pytest.approx(30.0 - 15.0)
    assert s1.m_p_kill[0, slot[0]] == 1.0 and s1.alive[0, BLUE + 3]
    s2, e2 = sim.transition(game, s1, none(), none(), RNG(0))
    assert not s2.alive[0, BLUE + 3]
    assert e2.fighters_destroyed.tolist() == [[1, 0]] and e2.fighters_lost.tolist() == [[0, 1]]
    assert s2.score.tolist() == [[100.0, -100.0]]
    # its second shot (t = 25 s, one fire interval later) flies at a dead target; the fighter
    # patrols again
    assert e2.missiles_fired.tolist() == [[1, 0]] and s2.m_active[0].sum() == 1
    assert s2.mode[0, RED_AA] == PATROL and s2.target[0, RED_AA] == -1
    s3, e3 = sim.transition(game, s2, none(), none(), RNG(0))
    assert not s3.m_active[0].any() and e3.fighters_lost.sum() == 0


def test_a_miss_spends_the_missile() -> None:
    s = still(GAME, {RED_AA: (0.0, 0.0, 0.0)})
    s.m_active[0, 5], s.m_target[0, 5], s.m_time[0, 5], s.m_p_kill[0, 5] = True, RED_AA, 4.0, 0.0
    s1, _ = sim.transition(GAME, s, none(), none(), RNG(0))
    assert s1.alive[0, RED_AA] and not s1.m_active.any()


def _incoming(s: FleetState, slot: int, target: int, time: float) -> None:
    s.m_active[0, slot], s.m_target[0, slot], s.m_shooter[0, slot] = True, target, RED_AS
    s.m_time[0, slot], s.m_p_kill[0, slot], s.m_kind[0, slot] = time, 1.0, AS
    s.m_x[0, slot], s.m_y[0, slot] = s.x[0, target] - 1000.0, s.y[0, target]


def test_a_destroyer_sinks_at_its_hit_points() -> None:
    s = still(GAME, {BLUE + 1: (90_000.0, 10_000.0, 180.0)})
    _incoming(s, 0, BLUE + 1, 3.0)
    s1, _ = sim.transition(GAME, s, none(), none(), RNG(0))
    assert s1.alive[0, BLUE + 1] and s1.hits[0, BLUE + 1] == 1  # 1 of 2 hits
    _incoming(s1, 1, BLUE + 1, 3.0)
    s2, e2 = sim.transition(GAME, s1, none(), none(), RNG(0))
    assert not s2.alive[0, BLUE + 1] and e2.ships_destroyed.tolist() == [[1, 0]]
    assert s2.score.tolist() == [[400.0, -400.0]] and not s2.done[0]


def test_sinking_the_last_carrier_ends_the_game_at_once() -> None:
    s = still(GAME, {})
    s.hits[0, BLUE] = GAME.ship.carrier_hits - 1
    _incoming(s, 0, BLUE, 3.0)
    s1, e1 = sim.transition(GAME, s, none(), none(), RNG(0))
    assert s1.done[0] and s1.winner[0] == 0 and s1.time[0] == 5.0  # the first substep
    assert e1.ships_lost.tolist() == [[0, 1]] and s1.score[0, 0] == 1500.0


@pytest.mark.parametrize(
    ("score", "winner"), [((100.0, 0.0), 0), ((0.0, 50.0), 1), ((0.0, 0.0), 2)]
)
def test_the_time_limit_ends_the_game_by_score(score: tuple[float, float], winner: int) -> None:
    game = FleetGame(time_limit=40.0)
    s = still(game, {})
    s.score[0] = score
    s1, _ = sim.transition(game, s, none(), none(), RNG(0))
    assert not s1.done[0] and s1.winner[0] == -1
    s2, _ = sim.transition(game, s1, none(), none(), RNG(0))
    assert s2.done[0] and s2.winner[0] == winner and s2.time[0] == 40.0


def test_done_games_are_frozen() -> None:
    s = sim.initial(GAME, 3, RNG(1))
    s.done[1], s.winner[1] = True, 0
    red = np.array([[A["accelerate"], 5, 0]] * 3)
    s1, events = sim.transition(GAME, s, red, red, RNG(2))
    assert_states_equal(games(s, slice(1, 2)), s1, rows=slice(1, 2))
    assert all((e[1] == 0).all() for e in events)
    assert s1.speed[0, 5] > s.speed[0, 5] and s1.speed[2, 5] > s.speed[2, 5]


INVALID = {
    "type out of range": (99, RED_AA, 0),
    "negative type": (-1, RED_AA, 0),
    "unit out of range": (A["accelerate"], U_SIDE, 0),
    "negative unit": (A["accelerate"], -1, 0),
    "dead unit": (A["accelerate"], 4, 0),
    "ship type for a fighter": (A["ship_speed_up"], RED_AA, 0),
    "fighter type for a ship": (A["accelerate"], 1, 0),
    "attack by a ship": (ATTACK, 1, 3),
    "target out of range": (ATTACK, RED_AA, U_SIDE),
    "undetected target": (ATTACK, RED_AA, 5),
    "dead target": (ATTACK, RED_AA, 4),
    "AA fighter at a ship": (ATTACK, RED_AA, 1),
    "AS fighter at a fighter": (ATTACK, RED_AS, 3),
    "no ammunition": (ATTACK, 7, 3),
}


@pytest.mark.parametrize("command", INVALID.values(), ids=INVALID.keys())
def test_invalid_commands_are_ignored(command: tuple[int, int, int]) -> None:
    place = {RED_AA: (-20_000.0, 0.0, 0.0), 7: (-20_000.0, 5000.0, 0.0), RED_AS: (0.0, 0.0, 0.0)}
    place |= {BLUE + 3: (20_000.0, 0.0, 180.0), BLUE + 1: (30_000.0, 0.0, 180.0)}
    place |= {BLUE + 5: (20_000.0, 110_000.0, 180.0), 1: (-60_000.0, 0.0, 0.0)}  # 5: too far
    s = still(GAME, place)
    s.ammo[0, 7] = 0
    ignored = sim.command(GAME, s, np.array([command]), none())
    assert_states_equal(ignored, sim.command(GAME, s, none(), none()))
    valid = sim.command(GAME, s, cmd(ATTACK, RED_AA, 3), none())
    assert valid.mode[0, RED_AA] == ATTACK and valid.target[0, RED_AA] == BLUE + 3


def _play(game: FleetGame, n: int, seed: int, steps: int, first: int = 0) -> FleetState:
    streams = [np.random.default_rng([seed, first + j]) for j in range(n)]
    pickers = [np.random.default_rng([seed, first + j, 1]) for j in range(n)]
    s = sim.initial(game, n, streams)
    for _ in range(steps):
        seen = sim.detected(game, s)
        commands = []
        for side in (0, 1):
            obs = observe(game, s, side, seen)
            rows = [
                sample_commands(
                    obs._replace(**{k: v[j : j + 1] for k, v in obs._asdict().items()}), pickers[j]
                )
                for j in range(n)
            ]
            commands.append(np.concatenate(rows))
        s, _ = sim.transition(game, s, commands[0], commands[1], streams)
    return s


def test_the_same_seed_gives_the_same_arrays() -> None:
    a, b = _play(GAME, 3, 7, 25), _play(GAME, 3, 7, 25)
    assert_states_equal(a, b)
    assert not np.array_equal(a.x, _play(GAME, 3, 8, 25).x)


def test_game_i_of_a_batch_equals_it_run_alone() -> None:
    batch = _play(GAME, 4, 3, 40)
    alone = _play(GAME, 1, 3, 40, first=2)
    assert_states_equal(alone, batch, rows=slice(2, 3))
    assert not np.array_equal(alone.x, batch.x[1:2])
    assert (~alone.alive).sum() >= 4  # units were killed: the rolls were used


def test_avoid_drops_a_decoy_and_beams_the_threat() -> None:
    s = still(GAME, {RED_AA: (-30_000.0, 0.0, 10.0), BLUE + 3: (0.0, 0.0, 180.0)})
    s.speed[0, RED_AA] = 200.0
    s1 = sim.command(GAME, s, cmd(A["avoid"], RED_AA), none())
    assert s1.decoys[0, RED_AA] == GAME.fighter.decoys - 1
    assert s1.decoy_time[0, RED_AA] == sim.DECOY_SECONDS
    s2, _ = sim.transition(GAME, s, cmd(A["avoid"], RED_AA), none(), RNG(0))
    # the threat is due east: steer perpendicular to the line of sight, on the side nearer
    # the heading of 10 deg (left: toward 90 deg; the line of sight turns as it flies north)
    assert 80.0 < np.rad2deg(s2.heading[0, RED_AA]) < 90.0
    assert s2.mode[0, RED_AA] == A["avoid"]
    lone = still(GAME, {RED_AA: (-30_000.0, 0.0, 10.0)})  # no threat: patrol again
    s3, _ = sim.transition(GAME, lone, cmd(A["avoid"], RED_AA), none(), RNG(0))
    assert s3.mode[0, RED_AA] == PATROL


def test_a_ship_fires_its_sam_at_the_nearest_enemy_fighter_in_its_zone() -> None:
    place = {1: (-60_000.0, 0.0, 0.0), BLUE + 3: (-30_000.0, 0.0, 0.0)}  # 30 km: outside
    place[BLUE + 4] = (-60_000.0, 24_000.0, 0.0)  # 24 km, inside the 25 km zone
    s = still(GAME, place)
    s1, events = sim.transition(GAME, s, none(), none(), RNG(0))
    fired = s1.m_active[0] & (s1.m_shooter[0] == 1)
    assert fired.sum() == 2 and set(s1.m_target[0, fired]) == {BLUE + 4}  # 15 s interval
    assert s1.ammo[0, 1] == GAME.ship.sam_missiles[1] - 2 and events.missiles_fired[0, 0] == 2


def test_launches_wait_for_a_free_missile_slot() -> None:
    game = FleetGame(max_missiles=1)
    s = still(game, {1: (-60_000.0, 0.0, 0.0), BLUE + 4: (-60_000.0, 20_000.0, 0.0)})
    s.m_active[0, 0], s.m_target[0, 0], s.m_time[0, 0] = True, 5, 1e6  # the only slot, busy
    s1, events = sim.transition(game, s, none(), none(), RNG(0))
    assert events.missiles_fired.sum() == 0 and s1.ammo[0, 1] == s.ammo[0, 1]
    assert s1.cooldown[0, 1] == 0.0  # it fires as soon as a slot frees


def test_return_flies_home_and_patrol_flies_to_the_octagon() -> None:
    s = still(GAME, {RED_AA: (0.0, 50_000.0, 180.0), RED_AA + 1: (0.0, -50_000.0, 180.0)})
    s.speed[0, [RED_AA, RED_AA + 1]] = 200.0
    red = np.array([[A["return"], RED_AA, 0]])
    s1, _ = sim.transition(GAME, s, red, none(), RNG(0))
    carrier = np.array([s.x[0, 0], s.y[0, 0]])
    for u in (RED_AA, RED_AA + 1):
        # RED_AA returns to the carrier at (-100 km, 0); RED_AA + 1 patrols (-35 km, 0)
        goal = carrier if u == RED_AA else sim.patrol_centres(GAME)[0]
        before = np.hypot(*(np.array([s.x[0, u], s.y[0, u]]) - goal))
        after = np.hypot(*(np.array([s1.x[0, u], s1.y[0, u]]) - goal))
        assert after < before - 1000.0
    np.testing.assert_allclose(sim.patrol_centres(GAME), [[-35_000.0, 0.0], [35_000.0, 0.0]])
