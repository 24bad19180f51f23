"""The fleet game's scripted sides: valid commands only, determinism, seeing only detected
enemies, known decisions on hand-made states, the panel as data and win rates in real games."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from uavspec.errors import UnknownKindError
from uavspec.fleet import sim
from uavspec.fleet.config import FleetGame
from uavspec.fleet.env import BatchedFleet
from uavspec.fleet.scripts import SCRIPTS, command_masks, make_script, valid_commands
from uavspec.fleet.scripts.air_to_air_cooperative import AIR_TO_AIR_COOPERATIVE
from uavspec.fleet.scripts.base import FleetScript
from uavspec.fleet.scripts.joint_air_defence import JOINT_AIR_DEFENCE
from uavspec.fleet.scripts.rule_family import RuleParams, RuleScript, panel
from uavspec.fleet.types import ATTACK, MACRO_ACTIONS, PATROL, FleetState

GAME = FleetGame()
US = GAME.side.units  # 11: carrier 0, destroyers 1-2, air-to-air 3-6, defence 7-8, strike 9-10
AVOID, RETURN = MACRO_ACTIONS.index("avoid"), MACRO_ACTIONS.index("return")
NAMED = ("air_to_air_cooperative", "joint_air_defence", "rule_family", "idle", "random")


def _scripts() -> list[tuple[str, FleetScript]]:
    out: list[tuple[str, FleetScript]] = [(name, make_script(name, seed=1)) for name in NAMED]
    out += [(name, RuleScript(p)) for name, p in panel(50, seed=0)[:8]]
    return out


def _random_states(n: int, seed: int) -> FleetState:
    """N arbitrary states: units anywhere on the map, some dead, any mode, target and
    ammunition, some missiles in flight at anyone."""
    rng = np.random.default_rng(seed)
    s = sim.initial(GAME, n, rng)
    u, m, w = 2 * US, GAME.max_missiles, GAME.half_width
    alive = rng.random((n, u)) < 0.8
    return replace(
        s,
        x=rng.uniform(-w, w, (n, u)) * rng.choice([0.3, 1.0], (n, 1)),
        y=rng.uniform(-w, w, (n, u)) * rng.choice([0.3, 1.0], (n, 1)),
        heading=rng.uniform(-np.pi, np.pi, (n, u)),
        order_heading=rng.uniform(-np.pi, np.pi, (n, u)),
        speed=rng.uniform(0, 340, (n, u)),
        alive=alive,
        mode=rng.integers(0, len(MACRO_ACTIONS), (n, u)),
        target=rng.integers(-1, u, (n, u)),
        ammo=rng.integers(0, 5, (n, u)),
        m_active=rng.random((n, m)) < 0.2,
        m_target=rng.integers(0, u, (n, m)),
        m_shooter=rng.integers(0, u, (n, m)),
        m_time=rng.uniform(0, 60, (n, m)),
        time=rng.uniform(0, 2000, n),
        done=rng.random(n) < 0.05,
    )


def _far_state(n: int = 1) -> FleetState:
    """Every unit alive, red's at x = -110 km and blue's at +110 km (nothing detected), at
    rest in their spawn modes."""
    s = sim.initial(GAME, n, np.random.default_rng(0))
    y = np.tile(np.linspace(-20_000.0, 20_000.0, US), 2)
    x = np.where(s.side == 0, -110_000.0, 110_000.0)
    return replace(s, x=np.tile(x, (n, 1)), y=np.tile(y, (n, 1)))


def _put(s: FleetState, unit: int, x: float, y: float) -> FleetState:
    xs, ys = s.x.copy(), s.y.copy()
    xs[:, unit], ys[:, unit] = x, y
    return replace(s, x=xs, y=ys)


def _apply(s: FleetState, cmd: np.ndarray, side: int) -> FleetState:
    """``side``'s commands applied by the simulator (nothing integrated); the other side's none."""
    none = np.zeros_like(cmd)
    return sim.command(GAME, s, *((cmd, none) if side == 0 else (none, cmd)))


def test_registry_holds_the_named_scripts_and_suggests() -> None:
    assert set(NAMED) <= set(SCRIPTS.names())
    with pytest.raises(UnknownKindError, match="did you mean"):
        make_script("joint_air_defense")


@pytest.mark.parametrize("side", [0, 1])
def test_commands_are_valid_on_arbitrary_states(side: int) -> None:
    for seed in range(3):
        s = _random_states(200, seed)
        for name, script in _scripts():
            cmd = script.act(s, side, GAME)
            assert cmd.shape == (200, 3) and cmd.dtype == np.int64, name
            assert valid_commands(cmd, s, side, GAME).all(), name
            assert (cmd[s.done] == 0).all(), name


def test_commands_are_valid_in_another_force_layout() -> None:
    """Two carriers, no destroyers, 3/1/2 fighters: the scripts read the layout from the game."""
    game = FleetGame.model_validate(
        {
            "side": {
                "carriers": 2,
                "destroyers": 0,
                "fighters": {"air_to_air": 3, "air_defence": 1, "air_to_surface": 2},
            }
        }
    )
    env = BatchedFleet(game, 16, seed=3)
    env.reset()
    scripts = [make_script("air_to_air_cooperative"), make_script("random", seed=2)]
    for _ in range(40):
        cmd = [sc.act(env.state, k, game) for k, sc in enumerate(scripts)]
        for k in (0, 1):
            assert valid_commands(cmd[k], env.state, k, game).all()
        env.step({"red": cmd[0], "blue": cmd[1]})


def test_valid_commands_rejects_what_the_simulator_ignores() -> None:
    s = _far_state(4)
    cmd = np.array([[ATTACK, 3, 0], [8, 3, 0], [PATROL, 0, 0], [0, 99, 99]])  # unseen target,
    # a ship command for a fighter, a fighter command for a ship, none (always valid)
    assert valid_commands(cmd, s, 0, GAME).tolist() == [False, False, False, True]


@pytest.mark.parametrize("name", ["air_to_air_cooperative", "joint_air_defence", "random"])
def test_same_seed_same_commands(name: str) -> None:
    a, b = make_script(name, seed=7), make_script(name, seed=7)
    for seed in range(4):
        s = _random_states(64, seed)
        np.testing.assert_array_equal(a.act(s, 0, GAME), b.act(s, 0, GAME))
        np.testing.assert_array_equal(a.act(s, 1, GAME), b.act(s, 1, GAME))


def test_random_depends_on_its_seed_and_covers_the_valid_types() -> None:
    s = _random_states(256, 0)
    a, b = (
        make_script("random", seed=0).act(s, 0, GAME),
        make_script("random", seed=1).act(s, 0, GAME),
    )
    assert not np.array_equal(a, b)
    type_mask, _, _ = command_masks(s, 0, GAME)
    assert type_mask[np.arange(256), a[:, 0]].all()
    assert {0, ATTACK, PATROL, 8} <= set(a[:, 0].tolist())


def test_panel_is_deterministic_distinct_and_named() -> None:
    first, again, other = panel(50, seed=3), panel(50, seed=3), panel(50, seed=4)
    assert first == again and first != other
    assert [name for name, _ in first] == [f"rule_{i:03d}" for i in range(50)]
    assert len({p for _, p in first}) == 50
    assert all(isinstance(p, RuleParams) for _, p in first)
    with pytest.raises(ValueError, match="n must be"):
        panel(0)


def test_the_named_rules_are_points_of_the_family() -> None:
    for name, params in (
        ("air_to_air_cooperative", AIR_TO_AIR_COOPERATIVE),
        ("joint_air_defence", JOINT_AIR_DEFENCE),
    ):
        s = _random_states(64, 5)
        np.testing.assert_array_equal(
            make_script(name).act(s, 1, GAME), RuleScript(params).act(s, 1, GAME)
        )
    assert RuleParams.model_validate(AIR_TO_AIR_COOPERATIVE.model_dump()) == AIR_TO_AIR_COOPERATIVE


@pytest.mark.parametrize("side", [0, 1])
def test_an_undetected_enemy_is_never_attacked(side: int) -> None:
    """A blue fighter 61 km from red's nearest air-to-air fighter (radar 60 km) is left
    alone; at 50 km the cooperative rule sends that fighter at it."""
    sign = 1.0 if side == 0 else -1.0
    own, enemy = side * US + 3, (1 - side) * US + 3  # an air-to-air fighter each
    base = _put(_far_state(), own, -20_000.0 * sign, 0.0)
    far = _put(base, enemy, 41_000.0 * sign, 0.0)
    near = _put(base, enemy, 30_000.0 * sign, 0.0)
    coop = make_script("air_to_air_cooperative")
    cmd = coop.act(far, side, GAME)
    assert cmd[0, 0] != ATTACK
    for seed in range(20):
        assert make_script("random", seed=seed).act(far, side, GAME)[0, 0] != ATTACK
    assert coop.act(near, side, GAME).tolist() == [[ATTACK, 3, 3]]


def test_air_to_air_fighters_attack_in_pairs() -> None:
    """Four air-to-air fighters and one detected enemy fighter: two go at it, one command a
    step, and then nothing changes."""
    s = _put(_far_state(), US + 4, 0.0, 0.0)
    for unit in range(3, 7):
        s = _put(s, unit, -20_000.0, 1_000.0 * unit)
    coop = make_script("air_to_air_cooperative")
    for _ in range(4):
        s = _apply(s, coop.act(s, 0, GAME), 0)
    attacking = (s.mode[0, 3:7] == ATTACK) & (s.target[0, 3:7] == US + 4)
    assert attacking.sum() == 2


def test_a_fighter_avoids_an_incoming_missile_first() -> None:
    s = _put(_far_state(), US + 4, 0.0, 0.0)
    s = _put(s, 3, -20_000.0, 0.0)
    active, tgt, shooter, time = (a.copy() for a in (s.m_active, s.m_target, s.m_shooter, s.m_time))
    active[0, 0], tgt[0, 0], shooter[0, 0], time[0, 0] = True, 5, US + 4, 10.0
    s = replace(s, m_active=active, m_target=tgt, m_shooter=shooter, m_time=time)
    assert make_script("air_to_air_cooperative").act(s, 0, GAME)[0, :2].tolist() == [AVOID, 5]
    no_avoid = RuleParams(**{**AIR_TO_AIR_COOPERATIVE.model_dump(), "avoid_on_missile": False})
    assert RuleScript(no_avoid).act(s, 0, GAME)[0, 0] != AVOID


def test_cooperative_strikes_a_detected_carrier_and_joint_does_not() -> None:
    """Blue's fleet seen by a red strike fighter 50 km off, no blue fighter near: the
    cooperative rule strikes the carrier (enemy unit 0); joint air defence never strikes."""
    s = _far_state()
    s = _put(s, 9, 60_000.0, 0.0)
    coop, joint = make_script("air_to_air_cooperative"), make_script("joint_air_defence")
    assert coop.act(s, 0, GAME).tolist() == [[ATTACK, 9, 0]]
    for _ in range(6):
        cmd = joint.act(s, 0, GAME)
        assert cmd[0, 0] != ATTACK
        s = _apply(s, cmd, 0)


def test_joint_ships_turn_away_from_a_seen_enemy() -> None:
    """Red's carrier heads east (0 rad) at an enemy fighter 50 km east, red's fighters all
    home and out of missiles: joint air defence turns it away (one heading step at a time);
    the cooperative rule (fighters kept home too) stops it instead."""
    s = _put(_far_state(), US + 3, -60_000.0, 0.0)
    oh, mode = s.order_heading.copy(), s.mode.copy()
    oh[0, 0] = 0.0
    mode[0, 3:US] = RETURN
    ammo = np.where(s.side == 0, 0, s.ammo)  # red's fighters spent: nothing to attack with
    s = replace(
        s, order_heading=oh, mode=mode, ammo=ammo, y=np.where(np.arange(2 * US) == 0, 0.0, s.y)
    )
    joint_cmd = make_script("joint_air_defence").act(s, 0, GAME)
    assert joint_cmd[0, 0] in (8, 9) and joint_cmd[0, 1] in (0, 1, 2)
    home = {f"{r}_station": "carrier" for r in ("air_to_air", "air_defence", "air_to_surface")}
    coop = RuleParams(**{**AIR_TO_AIR_COOPERATIVE.model_dump(), **home})
    cmd = RuleScript(coop).act(s, 0, GAME)
    assert cmd[0, 0] == MACRO_ACTIONS.index("ship_speed_down") and cmd[0, 1] in (0, 1, 2)


def test_round_robin_commands_units_in_turn_and_reset_restarts() -> None:
    """Every fighter needs a change (all sent home): round robin goes 3, 7, 9, ... through the
    fighters that need one, and reset(mask) restarts the games it names."""
    home = RuleParams(
        air_to_air_station="carrier",
        air_defence_station="carrier",
        air_to_surface_station="carrier",
        command_priority="round_robin",
        ship_policy="hold",
        ship_speed_fraction=0.5,
    )
    script = RuleScript(home)
    s = _far_state(2)
    units = [int(script.act(s, 0, GAME)[0, 1]) for _ in range(3)]
    assert units == [3, 4, 5]  # ships keep half speed: nothing to do; fighters in order
    script.reset(np.array([True, False]))
    cmd = script.act(s, 0, GAME)
    assert cmd[:, 1].tolist() == [3, 6] and (cmd[:, 0] == RETURN).all()


def test_masks_agree_with_the_observation() -> None:
    env = BatchedFleet(GAME, 16, seed=0)
    obs = env.reset()
    red, blue = make_script("random", seed=0), make_script("random", seed=1)
    for _ in range(30):
        for k, name in enumerate(("red", "blue")):
            type_mask, unit_mask, target_mask = command_masks(env.state, k, GAME)
            np.testing.assert_array_equal(type_mask, obs[name].type_mask)
            np.testing.assert_array_equal(unit_mask, obs[name].unit_mask)
            np.testing.assert_array_equal(target_mask, obs[name].target_mask)
        obs = env.step(
            {"red": red.act(env.state, 0, GAME), "blue": blue.act(env.state, 1, GAME)}
        ).observations


PAIRINGS = (
    ("air_to_air_cooperative", "joint_air_defence"),
    ("joint_air_defence", "air_to_air_cooperative"),
    ("air_to_air_cooperative", "idle"),
    ("idle", "air_to_air_cooperative"),
    ("joint_air_defence", "idle"),
    ("idle", "joint_air_defence"),
)
"""(red, blue) pairings played side by side, GAMES games each, in one batch."""
GAMES = 16


@pytest.fixture(scope="module")
def winners() -> dict[tuple[str, str], np.ndarray]:
    """(GAMES,) winners (0 red, 1 blue, 2 draw) of whole games per pairing; every command of
    every step checked valid."""
    env = BatchedFleet(GAME, GAMES * len(PAIRINGS), seed=11)
    env.reset()
    names = sorted({name for pair in PAIRINGS for name in pair})
    scripts = [{name: make_script(name, seed=k) for name in names} for k in (0, 1)]
    plays = np.repeat(np.array(PAIRINGS), GAMES, axis=0)  # (N, 2) names per game and side
    while not env.done.all():
        cmd = []
        for k in (0, 1):
            by_name = {name: sc.act(env.state, k, GAME) for name, sc in scripts[k].items()}
            c = np.stack([by_name[name][g] for g, name in enumerate(plays[:, k])])
            assert valid_commands(c, env.state, k, GAME).all()
            cmd.append(c)
        env.step({"red": cmd[0], "blue": cmd[1]})
    w = env.state.winner.reshape(len(PAIRINGS), GAMES)
    return {pair: w[i] for i, pair in enumerate(PAIRINGS)}


def _rates(w: dict[tuple[str, str], np.ndarray], a: str, b: str) -> tuple[float, float]:
    """``a``'s win and loss rates against ``b``, as red and as blue (GAMES each)."""
    as_red, as_blue = w[(a, b)], w[(b, a)]
    win = ((as_red == 0).sum() + (as_blue == 1).sum()) / (2 * GAMES)
    loss = ((as_red == 1).sum() + (as_blue == 0).sum()) / (2 * GAMES)
    return float(win), float(loss)


@pytest.mark.slow  # 96 whole games, ~8 s on an idle core
def test_cooperative_beats_joint_air_defence_on_both_sides(
    winners: dict[tuple[str, str], np.ndarray],
) -> None:
    win, loss = _rates(winners, "air_to_air_cooperative", "joint_air_defence")
    assert win > 0.5 and win > 2 * loss
    for pair in PAIRINGS[:2]:  # on each side on its own too
        w = winners[pair]
        coop = 0 if pair[0] == "air_to_air_cooperative" else 1
        assert (w == coop).mean() > (w == 1 - coop).mean()


@pytest.mark.slow  # 96 whole games, ~8 s on an idle core
def test_the_rules_beat_idle(winners: dict[tuple[str, str], np.ndarray]) -> None:
    win, loss = _rates(winners, "air_to_air_cooperative", "idle")
    assert win > 0.9 and loss == 0.0
    win, loss = _rates(winners, "joint_air_defence", "idle")
    assert loss == 0.0  # idle never comes within its defence radius: they draw
