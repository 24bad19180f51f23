"""Chen et al. 2024's terms and sensor in real games: the pair_relative sensor and the
between-terms read the game's bodies, and acceleration_magnitude makes the one-agent simulator
compute accelerations (the game's numbers, and other specs' unchanged)."""

from __future__ import annotations

import numpy as np
from game_specs import SPECS, pursuit

from uavspec.envs.core import BatchedSim
from uavspec.envs.game import BatchedGame
from uavspec.spec.loader import load_spec


def _random_steps(game: BatchedGame, steps: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    out = None
    for _ in range(steps):
        action = {a: rng.uniform(-1, 1, (game.num_envs, game.spaces[a].action_size))
                  for a in game.agents}  # fmt: skip
        out = game.step(action)
    assert out is not None and not game.done.any()
    return out


def test_pair_relative_in_a_game_of_an_attacker_a_defender_and_a_flag() -> None:
    sensors = [
        {"kind": "pair_relative", "name": "defender_to_attacker", "between": ["pursuer", "evader"],
         "position_scale": 20.0, "velocity_scale": 5.0},
        {"kind": "pair_relative", "name": "attacker_to_flag", "between": ["target", "self"],
         "position_scale": 20.0, "velocity_scale": 5.0},
    ]  # fmt: skip
    game = BatchedGame(pursuit({"scenario.agents.1.sensors": sensors}), 3, seed=0)
    game.reset()
    obs = _random_steps(game, 4).observation
    bodies, target = game.frames[0].others, game.frames[0].target
    evader, pursuer = bodies["evader"], bodies["pursuer"]
    expected = np.concatenate([
        (evader.position - pursuer.position) / 20.0, (evader.velocity - pursuer.velocity) / 5.0,
        (evader.position - target) / 20.0, evader.velocity / 5.0,
    ], axis=1)  # fmt: skip
    assert obs["evader"].shape == (3, 12)  # the paper's 12 relative states
    np.testing.assert_allclose(obs["evader"], expected, rtol=1e-5, atol=1e-6)
    assert np.abs(expected[:, 3:6]).max() > 0  # the agents moved


def test_the_terms_read_the_games_bodies_after_the_step() -> None:
    terms = [
        {"kind": "axis_inverse_exp", "between": ["self", "evader"], "shift": 1.0},
        {"kind": "axis_closing", "between": ["evader", "target"], "value": 0.5},
        {"kind": "axis_distance", "between": ["pursuer", "target"], "scale": 4.0},
        {"kind": "elapsed_time"},
        {"kind": "acceleration_magnitude", "norm": "l2"},
    ]
    game = BatchedGame(pursuit({"scenario.agents.0.rewards.terms": terms}), 4, seed=1)
    game.reset()
    _, reward, _, _, infos = _random_steps(game, 3)
    got = infos["pursuer"]["reward_terms"]
    bodies, target = game.frames[0].others, game.frames[0].target
    pursuer, evader = bodies["pursuer"], bodies["evader"]
    d = evader.position - pursuer.position
    np.testing.assert_allclose(
        got["axis_inverse_exp"], np.sum(np.exp(1 / np.maximum(np.abs(d), 0.5)) - 1, axis=1)
    )
    closing = np.sign((target - evader.position) * evader.velocity).sum(axis=1)
    np.testing.assert_allclose(got["axis_closing"], 0.5 * closing)
    np.testing.assert_allclose(
        got["axis_distance"], np.abs(target - pursuer.position).sum(axis=1) / 4.0
    )
    np.testing.assert_allclose(got["elapsed_time"], [0.3] * 4)  # 3 decisions of 0.1 s
    magnitude = np.linalg.norm(pursuer.acceleration, axis=1)
    np.testing.assert_allclose(got["acceleration_magnitude"], magnitude)
    assert magnitude.min() > 0
    np.testing.assert_allclose(reward["pursuer"], sum(got.values()))


def test_acceleration_magnitude_makes_the_one_agent_simulator_give_accelerations() -> None:
    over = {"rewards.terms": [{"kind": "acceleration_magnitude", "weight": -0.1},
                              {"kind": "elapsed_time", "weight": -1.0}]}  # fmt: skip
    spec = load_spec(SPECS / "quickstart.yaml", over)
    sim, game = BatchedSim(spec, 4, 0), BatchedGame(spec, 4, seed=0)
    assert sim.world.accelerations
    assert np.array_equal(sim.reset(), game.reset()["uav"])
    rng = np.random.default_rng(1)
    charged = []
    for t in range(20):
        action = rng.uniform(-1, 1, (4, sim.action_size))
        ours = sim.step(action)
        theirs = game.step({"uav": action})
        for name, value in ours.reward_terms.items():
            np.testing.assert_array_equal(theirs.infos["uav"]["reward_terms"][name], value)
        np.testing.assert_array_equal(ours.reward, theirs.reward["uav"])
        charged.append(ours.reward_terms["acceleration_magnitude"])
        mask = np.zeros(4, dtype=bool)
        mask[t % 4] = t % 7 == 0
        np.testing.assert_array_equal(sim.reset(mask), game.reset(mask)["uav"])
    assert np.min(charged) < 0  # a charge was paid


def test_specs_without_such_terms_or_sensors_compute_no_accelerations() -> None:
    sim = BatchedSim(load_spec(SPECS / "quickstart.yaml"), 2, 0)
    assert not sim.world.accelerations
    sim.reset()
    sim.step(np.zeros((2, sim.action_size)))
    assert sim.current_frame.body.acceleration is None and sim.world_state is not None
    assert sim.world_state.acceleration == ()
