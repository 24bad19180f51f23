"""Algorithm configs: registered, documented, validated from spec entries, torch-free."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.algos.algo_fast_configs import ONE_AGENT_KINDS
from uavspec.algos import ALGORITHM_CONFIGS, algorithm_config
from uavspec.errors import UavspecError, UnknownKindError
from uavspec.spec.models import AlgorithmSpec

KINDS = ONE_AGENT_KINDS


def test_the_four_algorithms_are_registered() -> None:
    assert KINDS == ["ddpg", "ppo", "reinforce", "sac"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_field_is_described(kind: str) -> None:
    cls = ALGORITHM_CONFIGS.get(kind)
    missing = [n for n, f in cls.model_fields.items() if n != "kind" and not f.description]
    assert missing == []


@pytest.mark.parametrize("kind", KINDS)
def test_spec_entry_validates_into_its_config(kind: str) -> None:
    entry = AlgorithmSpec.model_validate(
        {"kind": kind, "name": "mine", "gamma": 0.9, "actor": {"hidden": [8], "activation": "elu"}}
    )
    config = algorithm_config(entry)
    assert type(config) is ALGORITHM_CONFIGS.get(kind)
    assert (config.label, config.gamma, config.actor.hidden) == ("mine", 0.9, (8,))  # type: ignore[attr-defined]


@pytest.mark.parametrize("kind", KINDS)
def test_unknown_hyperparameter_is_rejected_with_its_name(kind: str) -> None:
    with pytest.raises(UavspecError, match="learning_rat"):
        algorithm_config(AlgorithmSpec.model_validate({"kind": kind, "learning_rat": 1e-3}))


def test_unknown_kind_suggests_a_close_name() -> None:
    with pytest.raises(UnknownKindError, match="did you mean 'ppo'"):
        algorithm_config(AlgorithmSpec(kind="pop"))


def test_ppo_dual_clip_must_exceed_one_and_minibatches_must_fit() -> None:
    with pytest.raises(UavspecError, match="dual_clip"):
        algorithm_config(AlgorithmSpec.model_validate({"kind": "ppo", "dual_clip": 0.9}))
    with pytest.raises(UavspecError, match="num_minibatches"):
        algorithm_config(
            AlgorithmSpec.model_validate(
                {"kind": "ppo", "num_envs": 1, "num_steps": 4, "num_minibatches": 8}
            )
        )


def test_importing_the_configs_does_not_import_torch() -> None:
    code = "import sys, uavspec.algos; assert 'torch' not in sys.modules, 'torch imported'"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_registered_kind_is_tested_as_one_agent_or_as_a_game() -> None:
    games = {
        k
        for k in ALGORITHM_CONFIGS.names()
        if getattr(ALGORITHM_CONFIGS.get(k), "plays_games", False)
    }
    assert games == {"independent", "maddpg"}
    assert sorted(set(ALGORITHM_CONFIGS.names()) - games) == ONE_AGENT_KINDS
