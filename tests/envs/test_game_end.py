"""How a game ended for each agent (the end code, Chen et al. 2024's state 13) and the target
as a landmark (``termination.target_success: false``)."""

from __future__ import annotations

import numpy as np
import pytest
from game_specs import pursuit

from uavspec.envs.game import BatchedGame
from uavspec.sim.types import END_CODES

FIXED = {
    "scenario.agents.0.spawn": {"kind": "fixed", "position": [0, 0, 4]},
    "scenario.agents.1.spawn": {"kind": "fixed", "position": [3, 3, 4]},
    "sensors": [{"kind": "game_end"}, {"kind": "time_fraction"}],
    "scenario.agents.0.sensors": None,
    "scenario.agents.1.sensors": None,
}
HOLD = np.zeros((2, 4))


def _game(**overrides: object) -> BatchedGame:
    game = BatchedGame(pursuit({**FIXED, **overrides}), 2, seed=0)
    game.reset()
    return game


def _toward(game: BatchedGame, mover: str, other: str) -> dict[str, np.ndarray]:
    where = game.positions()
    d = where[other] - where[mover]
    step = np.zeros((2, 4))
    step[:, :3] = d / np.linalg.norm(d, axis=1, keepdims=True)
    return {mover: step, other: HOLD}


def test_the_end_code_is_zero_in_play_and_names_the_winner_and_loser_at_the_end() -> None:
    game = _game()
    obs = game.reset()
    assert np.all(obs["pursuer"][:, 0] == 0)
    for _ in range(30):
        step = game.step(_toward(game, "pursuer", "evader"))
        if game.done.all():
            break
        assert np.all(step.observation["pursuer"][:, 0] == 0)
    assert game.done.all()
    assert END_CODES[int(step.observation["pursuer"][0, 0])] == "won"  # capture: pursuers
    assert END_CODES[int(step.observation["evader"][0, 0])] == "lost"


def test_the_time_limit_gives_both_the_tie_code() -> None:
    game = _game(**{"termination.max_steps": 3})
    for _ in range(3):
        step = game.step({"pursuer": HOLD, "evader": HOLD})
    assert game.done.all()
    # pursuit_1v1's time limit is the evaders' win: its outcome names a winner
    assert step.observation["evader"][:, 0].tolist() == [2.0, 2.0]
    tie = _game(**{"termination.max_steps": 3, "outcomes.1.winner": "tie"})
    for _ in range(3):
        step = tie.step({"pursuer": HOLD, "evader": HOLD})
    assert step.observation["evader"][:, 0].tolist() == [4.0, 4.0]
    assert step.observation["pursuer"][:, 0].tolist() == [4.0, 4.0]


def test_landing_below_a_height_outcome_is_the_lander_crashing() -> None:
    landed = {"kind": "below_height", "name": "landed", "body": "evader", "height": 3.5,
              "winner": "pursuers"}  # fmt: skip
    game = _game(**{"outcomes": [landed, {"kind": "time_limit", "winner": "tie"}]})
    down = np.zeros((2, 4))
    down[:, 2] = -1.0
    for _ in range(20):
        step = game.step({"pursuer": HOLD, "evader": down})
        if game.done.all():
            break
    assert step.infos["evader"]["outcome"].tolist() == ["landed", "landed"]
    assert step.observation["evader"][:, 0].tolist() == [1.0, 1.0]  # crashed
    assert step.observation["pursuer"][:, 0].tolist() == [2.0, 2.0]  # won


def test_the_scale_maps_the_codes() -> None:
    game = _game(**{"termination.max_steps": 1, "sensors.0.scale": 4.0})
    space = game.spaces["pursuer"]
    assert space.observation_high[0] == 1.0 and space.observation_low[0] == 0.0
    step = game.step({"pursuer": HOLD, "evader": HOLD})
    assert step.observation["pursuer"][:, 0].tolist() == [0.75, 0.75]  # lost (3) / 4


def test_a_one_agent_spec_refuses_the_end_code_sensor() -> None:
    from game_specs import SPECS

    from uavspec.errors import SpecError
    from uavspec.spec.loader import load_spec

    with pytest.raises(SpecError, match="sensor 'game_end' reads how a game ended"):
        load_spec(SPECS / "quickstart.yaml", {"sensors": [{"kind": "game_end"}]})


def test_a_target_that_is_a_landmark_ends_no_episode() -> None:
    onto_target = {"scenario.target.spawn": {"kind": "fixed", "position": [1.5, 1.5, 4]},
                   "scenario.target.radius": 0.5}  # fmt: skip
    ended = {}
    for success in (True, False):
        game = _game(**onto_target, **{"termination.target_success": success})
        for _ in range(20):  # the pursuer passes the target about 2 m before the capture
            step = game.step(_toward(game, "pursuer", "evader"))
            if step.terminated["pursuer"].any():
                break
        ended[success] = bool(step.terminated["pursuer"].any())
        if success:
            assert step.infos["pursuer"]["event"].tolist() == ["success", "success"]
        else:
            assert step.infos["pursuer"]["outcome"].tolist() == ["capture", "capture"]
    assert ended == {True: True, False: True}  # by its success, or later by the capture
