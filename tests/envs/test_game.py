"""The multi-agent game: the one-agent simulator's numbers at M = 1, batched vs single games,
groups of several agents, dead agents, and outcomes end to end."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from game_specs import SPECS, pursuit, three_agents

from uavspec.envs.core import BatchedSim
from uavspec.envs.game import BatchedGame
from uavspec.errors import SpecError
from uavspec.sim.world import frames_of, take_state
from uavspec.spec.loader import load_spec

ONE_AGENT = [
    SPECS / "quickstart.yaml",  # quadrotor, open field
    SPECS / "point_mass.yaml",  # random trees, rays
    SPECS / "sujecki2026" / "noise_dr.yaml",  # randomised sensor noise and dropout, wind
]


@pytest.mark.parametrize("path", ONE_AGENT, ids=lambda p: p.stem)
def test_one_agent_game_gives_the_simulators_numbers(path: Path) -> None:
    """The row trick keeps numbers: every array equal, bit for bit, partial resets included."""
    spec = load_spec(path)
    n, seed = 6, 5
    sim, game = BatchedSim(spec, n, seed), BatchedGame(spec, n, seed)
    (name,) = game.agents
    np.testing.assert_array_equal(game.reset()[name], sim.reset())
    rng = np.random.default_rng(seed)
    resets = 0
    for _ in range(205):  # past the quickstart's and point mass's 200-step limits
        action = rng.uniform(-1.2, 1.2, (n, sim.action_size))
        want = sim.step(action)
        obs, reward, terminated, truncated, infos = game.step({name: action})
        np.testing.assert_array_equal(obs[name], want.observation)
        np.testing.assert_array_equal(reward[name], want.reward)
        np.testing.assert_array_equal(terminated[name], want.terminated)
        np.testing.assert_array_equal(truncated[name], want.truncated)
        np.testing.assert_array_equal(infos[name]["event"], sim.outcome_names(want.outcome))
        np.testing.assert_array_equal(infos[name]["reward_vector"], want.reward_vector)
        assert infos[name]["reward_terms"].keys() == want.reward_terms.keys()
        for term, value in want.reward_terms.items():
            np.testing.assert_array_equal(infos[name]["reward_terms"][term], value)
        np.testing.assert_array_equal(game.positions()[name], sim.current_frame.body.position)
        finished = want.terminated | want.truncated
        np.testing.assert_array_equal(game.done, finished)
        if finished.any():
            resets += int(finished.sum())
            np.testing.assert_array_equal(game.reset(finished)[name], sim.reset(finished))
    assert resets > 0  # the partial resets were exercised


def _play(game: BatchedGame, actions: list[dict[str, np.ndarray]]) -> list[tuple]:
    out = []
    for step in actions:
        obs, reward, terminated, truncated, infos = game.step(step)
        out.append((obs, reward, terminated, truncated, {a: i["outcome"] for a, i in infos.items()},
                    game.positions()))  # fmt: skip
        if game.done.all():
            break
    return out


@pytest.mark.parametrize("which", ["pursuit", "three"])
def test_batched_games_equal_single_games_from_the_same_state(which: str, tmp_path: Path) -> None:
    """N games in one call step exactly as each game alone (no row reads another env's)."""
    spec = pursuit() if which == "pursuit" else three_agents(tmp_path)
    n = 4
    batched = BatchedGame(spec, n, seed=1)
    batched.reset()
    start = batched.state
    assert start is not None
    rng = np.random.default_rng(0)
    sizes = {a: s.action_size for a, s in batched.spaces.items()}
    actions = [{a: rng.uniform(-1, 1, (n, k)) for a, k in sizes.items()} for _ in range(40)]
    together = _play(batched, actions)
    for env in range(n):
        single = BatchedGame(spec, 1, seed=99)  # another seed: the state is given
        single.reset()
        single.state = take_state(single.world, start, np.array([env]))
        single.frames = frames_of(single.world, single.state)
        alone = _play(single, [{a: v[env : env + 1] for a, v in s.items()} for s in actions])
        for t, step in enumerate(alone):
            for part, part_alone in zip(together[t], step, strict=True):
                for agent, value in part_alone.items():
                    np.testing.assert_array_equal(value, part[agent][env : env + 1])


def test_a_spec_of_several_agents_never_loses_one(tmp_path: Path) -> None:
    spec = three_agents(tmp_path)
    with pytest.raises(SpecError, match="BatchedSim simulates one agent, but got 3"):
        BatchedSim(spec, 2, 0)
    game = BatchedGame(spec, 5, seed=2)
    assert game.agents == ("hunter", "blue_1", "blue_2")
    assert [g.agents for g in game.world.groups] == [("hunter",), ("blue_1", "blue_2")]
    obs = game.reset()
    assert obs.keys() == {"hunter", "blue_1", "blue_2"}
    assert obs["hunter"].shape == (5, 14) and obs["blue_1"].shape == (5, 20)
    positions = game.positions()
    assert np.all((positions["blue_1"][:, :2] >= 8) & (positions["blue_1"][:, :2] <= 12))
    assert np.all((positions["blue_2"][:, 0] <= -8) & (positions["blue_2"][:, 1] >= 8))
    zero = {a: np.zeros((5, 4)) for a in game.agents}
    out = game.step(zero)
    for part in out:
        assert part.keys() == {"hunter", "blue_1", "blue_2"}
    # each group row reads its own agent: blue_1's relative offset to the hunter is its own
    hunter = game.positions()["hunter"]
    for name in ("blue_1", "blue_2"):
        body = game.world.groups[1].agents.index(name)
        assert body in (0, 1)
        offset = hunter - game.positions()[name]
        # body frame at yaw 0 for blue_1 (no yaw range); distance in the 4th element
        scale = game.world.groups[1].sensors[0].position_scale  # type: ignore[attr-defined]
        np.testing.assert_allclose(
            out.observation[name][:, 3],
            np.minimum(np.linalg.norm(offset, axis=1) / scale, 1),
            rtol=1e-6,
        )


def test_a_dead_agent_is_frozen_earns_nothing_and_ends_once(tmp_path: Path) -> None:
    spec = three_agents(
        tmp_path, {"scenario.agents.1.spawn": {"kind": "fixed", "position": [10, 10, 0.6]}}
    )
    game = BatchedGame(spec, 2, seed=4)
    game.reset()
    down = {a: np.zeros((2, 4)) for a in game.agents}
    down["blue_1"] = np.tile([0.0, 0.0, -1.0, 0.0], (2, 1))  # into the ground
    ended, frozen = 0, None
    for _ in range(10):
        _, reward, terminated, truncated, infos = game.step(down)
        ended += int(terminated["blue_1"][0])
        if frozen is not None:
            np.testing.assert_array_equal(game.positions()["blue_1"], frozen)
            np.testing.assert_array_equal(reward["blue_1"], [0.0, 0.0])
            assert not terminated["blue_1"].any() and not truncated["blue_1"].any()
        if terminated["blue_1"].all():
            assert infos["blue_1"]["event"].tolist() == ["crash_ground"] * 2
            assert reward["blue_1"][0] == pytest.approx(
                sum(v[0] for v in infos["blue_1"]["reward_terms"].values())
            )
            frozen = game.positions()["blue_1"].copy()
    assert ended == 1
    assert not game.done.any()  # the others play on
    assert game.state is not None and game.state.alive.tolist() == [[True, False, True]] * 2


def _approach(n: int, speed: float = 1.0) -> dict[str, np.ndarray]:
    toward = np.tile([speed, speed, 0.0, 0.0], (n, 1)) / np.sqrt(2)
    return {"pursuer": toward, "evader": np.zeros((n, 4))}


def test_capture_ends_the_game_for_the_pursuers() -> None:
    fixed = {
        "scenario.agents.0.spawn": {"kind": "fixed", "position": [0, 0, 4]},
        "scenario.agents.1.spawn": {"kind": "fixed", "position": [3, 3, 4]},
    }
    game = BatchedGame(pursuit(fixed), 3, seed=0)
    game.reset()
    gaps = []
    for _ in range(30):
        _, _, terminated, truncated, infos = game.step(_approach(3))
        where = game.positions()
        gaps.append(np.linalg.norm(where["pursuer"] - where["evader"], axis=1))
        if game.done.any():
            break
    assert game.done.all() and len(gaps) < 30
    # not before: the pursuer was more than `within` away at the end of the decision before
    within = game.spec.outcomes[0].within
    assert np.all(gaps[-2] > within) and np.all(gaps[-1] < within + 0.6)
    assert infos["pursuer"]["outcome"].tolist() == ["capture"] * 3
    assert infos["evader"]["winner"].tolist() == ["pursuers"] * 3
    assert terminated["pursuer"].all() and terminated["evader"].all()
    assert not truncated["evader"].any()


def test_the_time_limit_gives_the_evaders_the_game_and_truncates() -> None:
    game = BatchedGame(pursuit({"termination.max_steps": 5}), 2, seed=0)
    game.reset()
    hold = {a: np.zeros((2, 4)) for a in game.agents}
    for _ in range(5):
        _, _, terminated, truncated, infos = game.step(hold)
    assert game.done.all()
    assert infos["evader"]["outcome"].tolist() == ["escape"] * 2
    assert infos["pursuer"]["winner"].tolist() == ["evaders"] * 2
    assert truncated["pursuer"].all() and not terminated["pursuer"].any()


def test_actions_must_name_every_agent_and_no_other() -> None:
    game = BatchedGame(pursuit(), 1, seed=0)
    game.reset()
    with pytest.raises(KeyError, match="no action for agent 'evader'"):
        game.step({"pursuer": np.zeros((1, 4))})
    with pytest.raises(KeyError, match="unknown agents"):
        game.step({"pursuer": np.zeros((1, 4)), "evader": np.zeros((1, 4)), "x": np.zeros(4)})


def test_a_team_out_of_play_loses_the_game_by_elimination(tmp_path: Path) -> None:
    """The hunter (red, alone) flies into the ground: blue, the team left, wins."""
    low = {"scenario.agents.0.spawn": {"kind": "fixed", "position": [0, 0, 0.6]}}
    game = BatchedGame(three_agents(tmp_path, low), 2, seed=4)
    game.reset()
    down = {a: np.zeros((2, 4)) for a in game.agents}
    down["hunter"] = np.tile([0.0, 0.0, -1.0, 0.0], (2, 1))
    for _ in range(10):
        _, _, terminated, truncated, infos = game.step(down)
        if game.done.any():
            break
    assert game.done.all()
    assert infos["blue_1"]["outcome"].tolist() == ["eliminated"] * 2
    assert infos["hunter"]["winner"].tolist() == ["blue"] * 2
    assert infos["hunter"]["event"].tolist() == ["crash_ground"] * 2
    assert infos["blue_2"]["event"].tolist() == ["running"] * 2  # the game ended it
    assert all(terminated[a].all() for a in game.agents)
    assert not any(truncated[a].any() for a in game.agents)


def test_elimination_is_switched_off_by_the_termination_key(tmp_path: Path) -> None:
    over = {
        "scenario.agents.0.spawn": {"kind": "fixed", "position": [0, 0, 0.6]},
        "termination.elimination": False,
    }
    game = BatchedGame(three_agents(tmp_path, over), 2, seed=4)
    game.reset()
    down = {a: np.zeros((2, 4)) for a in game.agents}
    down["hunter"] = np.tile([0.0, 0.0, -1.0, 0.0], (2, 1))
    for _ in range(10):
        infos = game.step(down).infos
    assert not game.done.any()  # the blues play on alone
    assert game.state is not None and game.state.alive.tolist() == [[False, True, True]] * 2
    assert infos["blue_1"]["outcome"].tolist() == ["running"] * 2


_FACE_TO_FACE = {
    "scenario.agents.0.spawn": {"kind": "fixed", "position": [0, 0, 4]},
    "scenario.agents.1.spawn": {"kind": "fixed", "position": [3, 3, 4]},
}


def test_a_collision_crashes_both_agents_and_pays_the_game_terms() -> None:
    terms = [
        {"kind": "capture", "name": "crashed", "outcome": "crash", "weight": -4.0},
        {"kind": "team_outcome", "tie": 0.25},
    ]
    crash = {"kind": "collision", "name": "crash", "between": ["pursuers", "evaders"]}
    over = {
        **_FACE_TO_FACE,
        "outcomes": [{**crash, "within": 0.6, "winner": "tie"}],
        "scenario.agents.0.rewards.terms": terms,
        "scenario.agents.1.rewards.terms": terms,
    }
    game = BatchedGame(pursuit(over), 2, seed=0)
    game.reset()
    paid = []
    for _ in range(40):
        _, reward, terminated, _, infos = game.step(_approach(2))
        paid.append(reward["pursuer"].copy())
        if game.done.any():
            break
    assert game.done.all()
    for name in game.agents:
        assert infos[name]["outcome"].tolist() == ["crash"] * 2
        assert infos[name]["winner"].tolist() == ["tie"] * 2
        assert infos[name]["event"].tolist() == ["crash_agent"] * 2
        assert terminated[name].all()
        np.testing.assert_array_equal(infos[name]["reward_terms"]["crashed"], [-4.0, -4.0])
        np.testing.assert_array_equal(infos[name]["reward_terms"]["team_outcome"], [0.25, 0.25])
    np.testing.assert_array_equal(paid[-1], [-3.75, -3.75])
    assert all(np.all(r == 0.0) for r in paid[:-1])  # nothing before the end


def test_capture_and_team_outcome_reward_the_capturer_and_charge_the_captured() -> None:
    def terms(sign: float) -> list[dict]:
        return [{"kind": "capture", "outcome": "capture", "weight": 10.0 * sign},
                {"kind": "team_outcome", "win": 1.0, "loss": -2.0}]  # fmt: skip

    over = {
        **_FACE_TO_FACE,
        "scenario.agents.0.rewards.terms": terms(1.0),
        "scenario.agents.1.rewards.terms": terms(-1.0),
    }
    game = BatchedGame(pursuit(over), 1, seed=0)
    game.reset()
    for _ in range(30):
        _, reward, _, _, infos = game.step(_approach(1))
        if game.done.any():
            break
        assert reward["pursuer"].tolist() == [0.0] and reward["evader"].tolist() == [0.0]
    assert infos["pursuer"]["outcome"].tolist() == ["capture"]
    assert reward["pursuer"].tolist() == [11.0]  # 10 for the capture, 1 for the win
    assert reward["evader"].tolist() == [-12.0]  # -10 captured, -2 for the loss


def test_rays_of_a_group_see_the_other_agents_not_themselves(tmp_path: Path) -> None:
    """blue_1 and blue_2 share a group (rows of one frame): each ray reads the nearest other
    agent, 10 m - 0.5 m away, and the hunter between them hides the far blue."""
    rays = {"kind": "rays", "angles_deg": [0.0, 180.0], "tags": ["agent"], "max_length": 40.0}
    over = {
        "sensors": [{**rays, "agent_radius": 0.5}],
        "scenario.agents.0.spawn": {"kind": "fixed", "position": [0, 0, 4]},
        "scenario.agents.1.spawn": {"kind": "fixed", "position": [10, 0, 4]},
        "scenario.agents.2.spawn": {"kind": "fixed", "position": [-10, 0, 4]},
        "scenario.agents.2.yaw_deg": [0.0, 0.0],
    }
    game = BatchedGame(three_agents(tmp_path, over), 2, seed=0)
    obs = game.reset()
    hit, miss = [1.0, 0.0, 9.5 / 40.0], [0.0, 1.0, 1.0]  # [agent, miss, distance]
    np.testing.assert_allclose(obs["blue_1"], [miss + hit] * 2, rtol=1e-6)  # hunter behind
    np.testing.assert_allclose(obs["blue_2"], [hit + miss] * 2, rtol=1e-6)  # hunter ahead


def test_frames_carry_each_bodys_mean_acceleration_over_the_last_decision() -> None:
    game = BatchedGame(pursuit(), 3, seed=0)
    game.reset()
    for frame in game.frames:
        assert np.array_equal(frame.body.acceleration, np.zeros((3, 3)))
    before = {a: game.frames[0].others[a].velocity.copy() for a in game.agents}
    game.step(_approach(3))
    period = game.spec.scenario.physics.control_period
    for frame in game.frames:
        for name, body in frame.others.items():
            expected = (body.velocity - before[name]) / period
            np.testing.assert_allclose(body.acceleration, expected, rtol=1e-12, atol=1e-12)
    assert np.abs(game.frames[0].others["pursuer"].acceleration).max() > 1.0
    game.reset(np.array([True, False, False]))
    assert np.array_equal(game.frames[0].others["pursuer"].acceleration[0], np.zeros(3))
    assert np.abs(game.frames[0].others["pursuer"].acceleration[1]).max() > 1.0


def test_the_one_agent_simulator_gives_the_worlds_accelerations() -> None:
    over = {"sensors": [{"kind": "acceleration"}, {"kind": "relative", "other": "target",
                         "quantities": ["acceleration"], "frame": "heading"}]}  # fmt: skip
    spec = load_spec(SPECS / "quickstart.yaml", over)
    sim, game = BatchedSim(spec, 4, 0), BatchedGame(spec, 4, seed=0)
    assert np.array_equal(sim.reset(), game.reset()["uav"])
    rng = np.random.default_rng(1)
    for t in range(30):
        action = rng.uniform(-1, 1, (4, sim.action_size))
        ours = sim.step(action).observation
        theirs = game.step({"uav": action}).observation["uav"]
        np.testing.assert_array_equal(ours, theirs)
        mask = np.zeros(4, dtype=bool)
        mask[t % 4] = t % 7 == 0
        np.testing.assert_array_equal(sim.reset(mask), game.reset(mask)["uav"])
    assert np.abs(ours[:, :3]).max() > 0
