"""The self_play section: documented defaults and the cross-field checks' messages."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from uavspec.selfplay import PoolSize, SelfPlay


def test_defaults_are_the_papers_and_documented() -> None:
    config = SelfPlay()
    assert (config.opponents, config.pool.pb, config.pool.db) == ("pb_db", 3, 3)
    assert (config.beat_win_rate, config.archive_when) == (0.55, "beats_pool_or_more_diverse")
    assert (config.window, config.play_latest_ratio) == (10, 0.5)  # ML-Agents' defaults
    assert config.initial == ["pretrained"] and config.diversity_ratio_side == "both"
    for model in (SelfPlay, PoolSize):
        for name, field in model.model_fields.items():
            assert field.description, f"{model.__name__}.{name} has no description"


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        (
            {"opponents": "performance", "pool": {"pb": 0, "db": 0}},
            "pool.pb \\+ pool.db must be >= 1 for opponents='performance', but got pool.pb=0, pool.db=0",
        ),
        (
            {"pool": {"pb": 2, "db": 0}},
            "pool.pb and pool.db must both be >= 1 for opponents='pb_db'",
        ),
        (
            {"opponents": "scripted"},
            "scripts must name at least one scripted opponent for opponents='scripted', "
            "scripted_share=0.0, but got scripts=\\[\\]",
        ),
        ({"scripted_share": 0.2}, "scripts must name at least one scripted opponent"),
        (
            {"scripts": ["a", "a"]},
            "scripts must be distinct non-empty names, but got scripts=\\['a', 'a'\\]",
        ),
        ({"scripts": ["self"]}, "scripts must not use the reserved names"),
        ({"initial": []}, "initial must name at least one entry for opponents='pb_db'"),
        (
            {"initial": ["pretrained", "rule_x"]},
            "initial must hold 'pretrained', 'scratch' or names of scripts, but got "
            "initial=\\['pretrained', 'rule_x'\\] \\(unknown: \\['rule_x'\\]",
        ),
        ({"beat_win_rate": 0.0}, "greater than 0"),
        ({"play_latest_ratio": 1.5}, "less than or equal to 1"),
        ({"window": 0}, "greater than or equal to 1"),
        ({"opponents": "elo"}, "Input should be 'pb_db'"),
        ({"swap_steps": 10}, "Extra inputs are not permitted"),
    ],
)
def test_inconsistent_choices_are_refused(fields: dict[str, object], message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        SelfPlay.model_validate(fields)


def test_consistent_choices_pass() -> None:
    SelfPlay(opponents="scripted", scripts=["rule_aa"], initial=[])
    SelfPlay(opponents="performance", pool={"pb": 4, "db": 0})
    SelfPlay(opponents="window", pool={"pb": 0, "db": 0})
    SelfPlay(initial=["scratch", "rule_aa"], scripts=["rule_aa"], scripted_share=0.25)
