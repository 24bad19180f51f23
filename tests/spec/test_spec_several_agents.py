"""Specs of several agents: refused for the one-agent env, accepted for the game, checked."""

from __future__ import annotations

from pathlib import Path

import pytest

from uavspec.errors import SpecError
from uavspec.spec.loader import load_spec

SPECS = Path(__file__).resolve().parents[2] / "specs"
PURSUIT = SPECS / "pursuit_1v1.yaml"


def _messages(path: Path, overrides: dict | None = None, *, several: bool = True) -> list[str]:
    with pytest.raises(SpecError) as error:
        load_spec(path, overrides, several_agents=several)
    return [f"{p.key}: {p.message}" for p in error.value.problems]


def test_the_game_path_accepts_several_agents_teams_and_outcomes() -> None:
    spec = load_spec(PURSUIT, several_agents=True)
    assert [a.name for a in spec.scenario.agents] == ["pursuer", "evader"]
    assert [a.team for a in spec.scenario.agents] == ["pursuers", "evaders"]
    assert [o.name for o in spec.outcomes] == ["capture", "escape"]


def test_the_one_agent_path_still_refuses_them_naming_the_keys() -> None:
    one_agent_study = {"algorithms": [], "curriculum": None, "evaluation": None}
    messages = _messages(PURSUIT, one_agent_study, several=False)  # sorted by line
    assert [m.split(":")[0] for m in messages] == [
        "scenario.agents.0.team", "scenario.agents.0.rewards.terms.0.kind", "scenario.agents.1",
        "scenario.agents.1.team", "scenario.agents.1.rewards.terms.0.kind", "outcomes",
    ]  # fmt: skip
    assert "teams are not supported yet" in messages[0]
    assert "reward term 'team_outcome' reads the game's outcome" in messages[1]
    assert "several agents are not supported yet" in messages[2]
    assert "outcomes are played by the multi-agent game only" in messages[5]


def test_outcomes_of_a_one_agent_spec_are_refused_unless_for_the_game() -> None:
    over = {"outcomes": [{"kind": "time_limit", "winner": "tie"}]}
    quickstart = SPECS / "quickstart.yaml"
    assert _messages(quickstart, over, several=False) == [
        "outcomes: outcomes are played by the multi-agent game only (uavspec.envs.game."
        "BatchedGame, a spec loaded with several_agents=True); the one-agent env would ignore them"
    ]
    # the study sections (stages, evaluation) are `uavspec run`'s, one agent only for now
    game = {**over, "curriculum": None, "evaluation": None}
    assert len(load_spec(quickstart, game, several_agents=True).outcomes) == 1


def test_unknown_bodies_winners_and_self_references_are_located() -> None:
    over = {
        "outcomes.0.between": ["pursuer", "evadr"],
        "outcomes.1.winner": "evaders_team",
        "scenario.agents.0.sensors.0.other": "pursuer",
        "scenario.agents.1.rewards.terms.1.other": "nobody",
    }
    assert _messages(PURSUIT, over) == [  # in the order of the overrides
        "outcomes.0.between.1: a body must be one of 'pursuer', 'evader', 'target', but got "
        "'evadr'; did you mean 'evader'?",
        "outcomes.1.winner: winner must be one of 'pursuers', 'evaders', 'tie', but got "
        "'evaders_team'; did you mean 'evaders'?",
        "scenario.agents.0.sensors.0.other: other (of agent 'pursuer') must be one of 'evader', "
        "'target', but got 'pursuer'",
        "scenario.agents.1.rewards.terms.1.other: other (of agent 'evader') must be one of "
        "'pursuer', 'target', but got 'nobody'",
    ]


def test_one_agent_specs_dump_without_outcomes() -> None:
    """So a one-agent spec's hash (the study's and the goldens') is unchanged."""
    assert "outcomes" not in load_spec(SPECS / "quickstart.yaml").model_dump(mode="json")


def test_game_reward_terms_are_refused_for_the_one_agent_env() -> None:
    over = {"rewards.terms": [{"kind": "team_outcome"}, {"kind": "time_penalty"}]}
    assert _messages(SPECS / "quickstart.yaml", over, several=False) == [
        "rewards.terms.0.kind: reward term 'team_outcome' reads the game's outcome, which only "
        "the multi-agent game has (uavspec.envs.game.BatchedGame, a spec loaded with "
        "several_agents=True); the one-agent env has none"
    ]


def test_capture_names_an_outcome_and_agent_distance_another_agent() -> None:
    over = {
        "scenario.agents.0.rewards.terms": [
            {"kind": "capture", "outcome": "captur"},
            {"kind": "capture", "name": "won", "outcome": "eliminated"},
            {"kind": "agent_distance", "other": "target"},
        ],
    }
    assert _messages(PURSUIT, over) == [  # by line
        "scenario.agents.0.rewards.terms.0.outcome: outcome (of agent 'pursuer') must be one of "
        "'capture', 'escape', 'eliminated', 'all_ended', 'timeout', but got 'captur'; did you "
        "mean 'capture'?",
        "scenario.agents.0.rewards.terms.2.other: other (of agent 'pursuer') must be one of "
        "'evader', but got 'target'",
    ]
    over["termination.elimination"] = False  # no `eliminated` outcome then
    assert "got 'eliminated'" in _messages(PURSUIT, over)[1]


def test_a_collision_names_agents_or_teams() -> None:
    crash = {"kind": "collision", "between": ["pursuers", "evadr"], "within": 0.5, "winner": "tie"}
    capture = {"kind": "proximity", "name": "capture", "between": ["pursuer", "evader"],
               "within": 1.0, "winner": "pursuers"}  # fmt: skip
    assert _messages(PURSUIT, {"outcomes": [crash, capture]}) == [
        "outcomes.0.between.1: an agent or team must be one of 'pursuer', 'evader', 'pursuers', "
        "'evaders', but got 'evadr'; did you mean 'evader'?"
    ]
    crash["between"] = ["pursuers", "evader"]
    spec = load_spec(PURSUIT, {"outcomes": [crash, capture]}, several_agents=True)
    assert spec.outcomes[0].within == 0.5


def test_elimination_is_on_by_default_and_dumped_only_when_off() -> None:
    spec = load_spec(PURSUIT, several_agents=True)
    assert spec.termination.elimination
    assert "elimination" not in spec.model_dump(mode="json")["termination"]
    off = load_spec(PURSUIT, {"termination.elimination": False}, several_agents=True)
    assert off.model_dump(mode="json")["termination"]["elimination"] is False


def test_the_bodies_of_between_fields_of_sensors_and_terms_are_located() -> None:
    over = {
        "scenario.agents.0.sensors": [
            {"kind": "pair_relative", "between": ["evadr", "target"]},
            {"kind": "pair_relative", "name": "own", "between": ["self", "self"]},
        ],
        "scenario.agents.1.rewards.terms": [
            {"kind": "axis_closing", "between": ["self", "pursuer"]},
            {"kind": "axis_distance", "between": ["pursuer", "targt"]},
        ],
    }
    bodies = "'self', 'target', 'pursuer', 'evader'"
    assert _messages(PURSUIT, over) == [  # by line
        f"scenario.agents.0.sensors.0.between.0: a body (of agent 'pursuer') must be one of "
        f"{bodies}, but got 'evadr'; did you mean 'evader'?",
        "scenario.agents.0.sensors.1.between: between must name two different bodies, but got "
        "['self', 'self']",
        f"scenario.agents.1.rewards.terms.1.between.1: a body (of agent 'evader') must be one "
        f"of {bodies}, but got 'targt'; did you mean 'target'?",
    ]
    over["scenario.agents.1.rewards.terms"][1]["between"] = ["pursuer", "target"]
    over["scenario.agents.0.sensors"] = [{"kind": "pair_relative", "between": ["evader", "self"]}]
    spec = load_spec(PURSUIT, over, several_agents=True)
    assert spec.scenario.agents[1].rewards.terms[1].between == ("pursuer", "target")


def test_a_one_agent_spec_reads_only_self_and_the_target_between() -> None:
    over = {
        "sensors": [{"kind": "pair_relative", "between": ["self", "target"]}],
        "rewards.terms": [{"kind": "axis_inverse_exp", "between": ["target", "uav"]},
                          {"kind": "axis_distance", "between": ["self", "target"]}],
    }  # fmt: skip
    quickstart = SPECS / "quickstart.yaml"
    assert _messages(quickstart, over, several=False) == [
        "rewards.terms.0.between.1: a body (of agent 'uav') must be one of 'self', 'target', "
        "but got 'uav'"
    ]
    over["rewards.terms"][0]["between"] = ["target", "self"]
    spec = load_spec(quickstart, over)
    assert [t.kind for t in spec.rewards.terms] == ["axis_inverse_exp", "axis_distance"]


def test_spec_wide_sensors_and_rewards_are_needed_only_by_agents_without_their_own() -> None:
    from pathlib import Path

    from uavspec.errors import SpecError
    from uavspec.spec.loader import load_spec

    specs = Path(__file__).resolve().parents[2] / "specs"
    spec = load_spec(specs / "pursuit_1v1.yaml", {"rewards": None, "sensors": None})
    assert spec.rewards is None and spec.sensors is None
    assert spec.agent_rewards(1).terms[0].kind == "team_outcome"
    with pytest.raises(SpecError, match="agents \\['uav'\\] name no rewards of their own"):
        load_spec(specs / "quickstart.yaml", {"rewards": None})
