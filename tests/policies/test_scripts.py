"""Scripted policies: hand-computed commands for each script and control mode, batched rows
act as single rows, errors for unknown scripts and unsupported control, and games played by
scripts end as they should (a pursuer catches a holding evader; an evader does not crash)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from uavspec.envs.game import BatchedGame
from uavspec.errors import UavspecError, UnknownKindError
from uavspec.policies.base import GameView, Policy
from uavspec.policies.facts import AgentFacts, game_facts, spec_facts
from uavspec.policies.registry import SCRIPTS, script_class
from uavspec.policies.scripts.base import Script
from uavspec.sim.rotation import quat_from_yaw
from uavspec.sim.types import BodyState, take_body
from uavspec.spec.loader import load_spec
from uavspec.spec.models import Spec

PURSUIT = Path(__file__).resolve().parents[2] / "specs" / "pursuit_1v1.yaml"

EXAMPLES: dict[str, dict[str, Any]] = {
    "pursue": {"script": "pursue", "other": "evader", "lead_time": 0.5},
    "evade": {"script": "evade", "other": "pursuer"},
    "goto_target": {"script": "goto_target"},
    "hold": {"script": "hold"},
}
"""A config of every registered script (the registry-wide tests read them)."""


def _spec(pursuer: dict[str, Any] | None = None) -> Spec:
    """pursuit_1v1 (box x, y in [-20, 20], ground 0, ceiling 12; pursuer 6 m/s, evader 5 m/s,
    both world-frame point masses of radius 0.25), the pursuer's dynamics replaced."""
    overrides = {} if pursuer is None else {"scenario.agents.0.dynamics": pursuer}
    return load_spec(PURSUIT, overrides, several_agents=True)


def _script(spec: Spec, agent: str, **config: Any) -> Script:
    facts = spec_facts(spec)
    cls = script_class(config["script"])
    return cls(cls.Config.model_validate(config), facts[agent], facts)


def _body(position: Any, velocity: Any = (0, 0, 0), yaw: float = 0.0) -> BodyState:
    p = np.atleast_2d(np.asarray(position, dtype=np.float64))
    v = np.broadcast_to(np.asarray(velocity, dtype=np.float64), p.shape).copy()
    return BodyState(p, v, quat_from_yaw(np.full(len(p), yaw)), np.zeros_like(p))


def _view(agent: str, mine: BodyState, other: BodyState, target: Any = (0, 0, 11.5)) -> GameView:
    other_name = "evader" if agent == "pursuer" else "pursuer"
    n = mine.position.shape[0]
    alive = {agent: np.ones(n, bool), other_name: np.ones(n, bool)}
    t = np.broadcast_to(np.asarray(target, dtype=np.float64), (n, 3)).copy()
    names = ("vx", "vy", "vz", "yaw_rate")
    return GameView(agent, {agent: mine, other_name: other}, t, names, alive)


def _act(script: Script, view: GameView) -> np.ndarray:
    return script.act(np.zeros((view.target.shape[0], 1), np.float32), view=view)


# --- hand-computed commands --------------------------------------------------------------


def test_pursue_commands_full_speed_toward_the_other_world_frame() -> None:
    """(0, 0, 5) -> (3, 4, 5): unit (0.6, 0.8, 0) at the full 6 m/s = command (0.6, 0.8, 0)."""
    pursue = _script(_spec(), "pursuer", script="pursue", other="evader")
    view = _view("pursuer", _body([0, 0, 5]), _body([3, 4, 5]))
    np.testing.assert_allclose(_act(pursue, view), [[0.6, 0.8, 0.0, 0.0]], atol=1e-6)


def test_pursue_leads_the_others_velocity() -> None:
    """The other at (3, 0, 5) flying (0, 4, 0) m/s, lead 1 s: aim at (3, 4, 5)."""
    pursue = _script(_spec(), "pursuer", script="pursue", other="evader", lead_time=1.0)
    view = _view("pursuer", _body([0, 0, 5]), _body([3, 0, 5], [0, 4, 0]))
    np.testing.assert_allclose(_act(pursue, view), [[0.6, 0.8, 0.0, 0.0]], atol=1e-6)


def test_pursue_in_the_heading_frame_turns_the_command_by_minus_yaw() -> None:
    """Heading 90° (body x = world north): world (0.6, 0.8) is body (0.8, -0.6)."""
    spec = _spec({"kind": "point_mass", "control": "velocity", "frame": "heading"})
    pursue = _script(spec, "pursuer", script="pursue", other="evader")
    view = _view("pursuer", _body([0, 0, 5], yaw=np.pi / 2), _body([3, 4, 5]))
    np.testing.assert_allclose(_act(pursue, view), [[0.8, -0.6, 0.0, 0.0]], atol=1e-6)


def test_pursue_keeps_a_quadrotors_horizontal_and_vertical_limits() -> None:
    """Quadrotor 5 m/s across, 2 m/s up. Toward (3, 0, 9) from (0, 0, 5), direction (0.6, 0,
    0.8): full speed min(5 / 0.6, 2 / 0.8) = 2.5 m/s, v = (1.5, 0, 2) = command (0.3, 0, 1);
    straight up: 2 m/s = command (0, 0, 1); heading 90°: world (1.5, 0) is body (0, -1.5)."""
    spec = _spec({"kind": "quadrotor", "control": "velocity"})
    pursue = _script(spec, "pursuer", script="pursue", other="evader")
    mine = _body([[0, 0, 5], [0, 0, 5], [0, 0, 5]])
    mine = BodyState(mine.position, mine.velocity, quat_from_yaw(np.array([0, 0, np.pi / 2])),
                     mine.angular_velocity)  # fmt: skip
    view = _view("pursuer", mine, _body([[3, 0, 9], [0, 0, 8], [3, 0, 9]]))
    want = [[0.3, 0.0, 1.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, -0.3, 1.0, 0.0]]
    np.testing.assert_allclose(_act(pursue, view), want, atol=1e-6)


def test_evade_flees_at_full_speed_far_from_the_bounds() -> None:
    """From a pursuer at (-3, -4, 6) to (0, 0, 6): (0.6, 0.8, 0) of the evader's 5 m/s."""
    evade = _script(_spec(), "evader", script="evade", other="pursuer")
    view = _view("evader", _body([0, 0, 6]), _body([-3, -4, 6]))
    np.testing.assert_allclose(_act(evade, view), [[0.6, 0.8, 0.0, 0.0]], atol=1e-6)


def test_evade_turns_along_a_wall_instead_of_into_it() -> None:
    """Fleeing east, straight at the wall x = 20: at the clearance (1 m from the body, centre
    at 20 - 0.25 - 1 = 18.75) nothing is left of the flight east; it slides along the wall
    at full speed (the tangent z x n = (0, -1, 0)). Farther (x = 17) it still flies partly
    east but turns south; beside the wall the flight along it is untouched."""
    evade = _script(_spec(), "evader", script="evade", other="pursuer")
    mine = _body([[18.75, 0, 6], [17.0, 0, 6], [18.75, 0, 6]])
    other = _body([[10, 0, 6], [10, 0, 6], [18.75, -5, 6]])
    action = _act(evade, _view("evader", mine, other))
    np.testing.assert_allclose(action[0], [0.0, -1.0, 0.0, 0.0], atol=1e-6)
    assert 0.0 < action[1, 0] < 1.0 and action[1, 1] < 0.0
    np.testing.assert_allclose(action[2], [0.0, 1.0, 0.0, 0.0], atol=1e-6)


def test_evade_does_not_dive_into_the_ground() -> None:
    """A pursuer straight above, the evader at the ground's clearance (centre 1.25 m): no
    flight down is left; it flies off horizontally (+x) at full speed."""
    evade = _script(_spec(), "evader", script="evade", other="pursuer")
    view = _view("evader", _body([0, 0, 1.25]), _body([0, 0, 4]))
    np.testing.assert_allclose(_act(evade, view), [[1.0, 0.0, 0.0, 0.0]], atol=1e-6)


def test_goto_target_slows_down_within_the_approach_time() -> None:
    """Target 4 m above: min(6 m/s, 4 m / 1 s) = 4 m/s up = command 4 / 6; 30 m away: full."""
    goto = _script(_spec(), "pursuer", script="goto_target")
    mine = _body([[0, 0, 5], [0, -20, 5]])
    view = _view("pursuer", mine, _body([[9, 9, 9], [9, 9, 9]]), target=[[0, 0, 9], [0, 10, 5]])
    np.testing.assert_allclose(_act(goto, view), [[0, 0, 4 / 6, 0], [0, 1, 0, 0]], atol=1e-6)


def test_hold_commands_zero() -> None:
    hold = _script(_spec(), "evader", script="hold")
    view = _view("evader", _body([0, 0, 5], [3, 1, 0]), _body([3, 4, 5]))
    np.testing.assert_array_equal(_act(hold, view), np.zeros((1, 4), np.float32))


def test_scripts_stop_once_the_other_is_out_of_play() -> None:
    pursue = _script(_spec(), "pursuer", script="pursue", other="evader")
    view = _view("pursuer", _body([[0, 0, 5], [0, 0, 5]]), _body([[3, 4, 5], [3, 4, 5]]))
    view.alive["evader"][1] = False
    np.testing.assert_allclose(_act(pursue, view), [[0.6, 0.8, 0, 0], [0, 0, 0, 0]], atol=1e-6)


# --- every registered script -------------------------------------------------------------


def test_every_script_has_an_example() -> None:
    assert sorted(EXAMPLES) == SCRIPTS.names()


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_scripts_are_batched_deterministic_policies(name: str) -> None:
    """N rows in one call act as each row alone, in [-1, 1], the same every call."""
    spec = _spec()
    game = BatchedGame(spec, 6, seed=2)
    obs = game.reset()
    for _ in range(5):
        game.step({a: np.full((6, 4), 0.3) for a in game.agents})
    agent = "evader" if EXAMPLES[name].get("other") == "pursuer" else "pursuer"
    script = _script(spec, agent, **EXAMPLES[name])
    assert isinstance(script, Policy)
    view = game.view(agent)
    together = script.act(obs[agent], view=view)
    assert together.shape == (6, 4) and together.dtype == np.float32
    assert np.all(np.abs(together) <= 1.0)
    np.testing.assert_array_equal(together, script.act(obs[agent], view=view))
    for i in range(6):
        one = GameView(
            agent,
            {k: take_body(b, np.arange(i, i + 1)) for k, b in view.bodies.items()},
            view.target[i : i + 1],
            view.action_names,
            {k: v[i : i + 1] for k, v in view.alive.items()},
        )  # fmt: skip
        np.testing.assert_array_equal(
            script.act(obs[agent][i : i + 1], view=one), together[i : i + 1]
        )


# --- errors --------------------------------------------------------------------------------


def test_unknown_script_suggests_a_name() -> None:
    with pytest.raises(UnknownKindError, match="did you mean 'pursue'"):
        script_class("persue")


@pytest.mark.parametrize(
    ("dynamics", "control"),
    [
        ({"kind": "point_mass", "control": "acceleration"}, "acceleration"),
        ({"kind": "quadrotor", "control": "attitude"}, "attitude"),
        ({"kind": "quadrotor", "control": "motors"}, "motors"),
    ],
)
def test_a_control_mode_no_script_commands_is_refused(
    dynamics: dict[str, Any], control: str
) -> None:
    with pytest.raises(
        UavspecError, match=rf"script 'hold' .*agent 'pursuer'.*control '{control}'"
    ):
        _script(_spec(dynamics), "pursuer", script="hold")


def test_other_must_name_another_agent() -> None:
    with pytest.raises(
        UavspecError, match=r"other must be another agent .*other='evadr'.*'evader'"
    ):
        _script(_spec(), "pursuer", script="pursue", other="evadr")
    with pytest.raises(UavspecError, match="other='pursuer'"):
        _script(_spec(), "pursuer", script="pursue", other="pursuer")


def test_a_script_needs_the_view_of_its_agent() -> None:
    spec = _spec()
    game = BatchedGame(spec, 2, seed=0)
    obs = game.reset()
    pursue = _script(spec, "pursuer", script="pursue", other="evader")
    with pytest.raises(UavspecError, match=r"view=game.view\('pursuer'\)"):
        pursue.act(obs["pursuer"])
    with pytest.raises(UavspecError, match="view of agent 'evader'"):
        pursue.act(obs["pursuer"], view=game.view("evader"))


def test_spec_facts_equal_game_facts() -> None:
    spec = _spec()
    from_game, from_spec = game_facts(BatchedGame(spec, 1, seed=0)), spec_facts(spec)
    assert list(from_game) == list(from_spec) == ["pursuer", "evader"]
    for name in from_game:
        a: AgentFacts = from_game[name]
        b = from_spec[name]
        assert (a.dynamics, a.scene, a.spaces.observation_layout) == (
            b.dynamics,
            b.scene,
            b.spaces.observation_layout,
        )


def test_game_view_reads_the_games_now() -> None:
    spec = _spec()
    game = BatchedGame(spec, 3, seed=1)
    game.reset()
    view = game.view("evader")
    assert view.agent == "evader" and view.action_names == ("vx", "vy", "vz", "yaw_rate")
    np.testing.assert_array_equal(view.bodies["pursuer"].position, game.positions()["pursuer"])
    assert view.target.shape == (3, 3) and all(v.all() for v in view.alive.values())
    with pytest.raises(KeyError, match="no agent named 'nobody'"):
        game.view("nobody")


# --- games played by scripts -----------------------------------------------------------------


def _play(
    spec: Spec, configs: dict[str, dict[str, Any]], n: int, seed: int
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Every game to its end; (N,) game outcomes and agent -> (N,) the agent's own last event."""
    game = BatchedGame(spec, n, seed)
    facts = game_facts(game)
    policies = {}
    for agent, config in configs.items():
        cls = script_class(config["script"])
        policies[agent] = cls(cls.Config.model_validate(config), facts[agent], facts)
    obs = game.reset()
    outcome = np.full(n, "", dtype=object)
    events = {a: np.full(n, "running", dtype=object) for a in configs}
    while not game.done.all():
        before = game.done.copy()
        actions = {a: p.act(obs[a], view=game.view(a)) for a, p in policies.items()}
        obs, _, terminated, truncated, infos = game.step(actions)
        ended = game.done & ~before
        outcome[ended] = infos["pursuer"]["outcome"][ended]
        for a in configs:
            mine = terminated[a] | truncated[a]
            events[a][mine] = infos[a]["event"][mine]
    return outcome, events


def test_a_scripted_pursuer_catches_a_holding_evader() -> None:
    """pursuit_1v1: spawns ~35 m apart, 6 m/s: a capture in about 6 s of the 20 s allowed."""
    outcome, events = _play(
        _spec(),
        {"pursuer": {"script": "pursue", "other": "evader"}, "evader": {"script": "hold"}},
        32,
        0,
    )
    assert np.mean(outcome == "capture") >= 0.9, outcome
    assert not np.isin(events["pursuer"], ["crash_ground", "out_of_bounds"]).any()


@pytest.mark.parametrize(
    "evader",
    [None, {"kind": "quadrotor", "control": "velocity"}],
    ids=["point_mass", "quadrotor"],
)
def test_a_scripted_evader_keeps_inside_the_world(evader: dict[str, Any] | None) -> None:
    """Evading a pursuer (or fleeing one that holds) for 20 s never crashes or leaves the box."""
    overrides = {} if evader is None else {"scenario.agents.1.dynamics": evader}
    spec = load_spec(PURSUIT, overrides, several_agents=True)
    for pursuer in ({"script": "pursue", "other": "evader"}, {"script": "hold"}):
        configs = {"pursuer": pursuer, "evader": {"script": "evade", "other": "pursuer"}}
        _, events = _play(spec, configs, 32, 1)
        assert not np.isin(events["evader"], ["crash_ground", "out_of_bounds"]).any(), events


def test_a_scripted_quadrotor_pursuer_catches_a_holding_evader() -> None:
    spec = _spec({"kind": "quadrotor", "control": "velocity"})
    outcome, _ = _play(
        spec,
        {"pursuer": {"script": "pursue", "other": "evader"}, "evader": {"script": "hold"}},
        8,
        0,
    )
    assert np.mean(outcome == "capture") >= 0.75, outcome
