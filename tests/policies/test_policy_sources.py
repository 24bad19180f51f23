"""Policy sources: validation errors name the key, make_policy builds scripts and wraps
checkpoints (sizes and bounds checked against the agent), role is refused for now."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import uavspec
from uavspec.algos import train
from uavspec.envs.single_view import GameAgentVectorEnv
from uavspec.errors import CompatibilityError, SpecError, UavspecError
from uavspec.policies.base import Policy
from uavspec.policies.facts import spec_facts
from uavspec.policies.scripts.pursue import Pursue
from uavspec.policies.sources import (
    CheckpointPolicy,
    CheckpointSource,
    make_policy,
    policy_source,
)
from uavspec.spec.loader import load_spec
from uavspec.spec.models import AlgorithmSpec

SPECS = Path(__file__).resolve().parents[2] / "specs"
PURSUIT = SPECS / "pursuit_1v1.yaml"

TINY_PPO = {
    "kind": "ppo",
    "total_timesteps": 256,
    "num_envs": 2,
    "num_steps": 64,
    "num_minibatches": 2,
    "update_epochs": 1,
    "eval_episodes": 0,
    "actor": {"hidden": [8], "activation": "tanh"},
    "critic": {"hidden": [8], "activation": "tanh"},
}


@pytest.mark.parametrize(
    ("data", "key", "message"),
    [
        ({"kind": "scripted", "script": "persue", "other": "evader"}, "policy.script",
         "did you mean 'pursue'"),
        ({"kind": "scripted", "script": "pursue"}, "policy.other", "missing required key"),
        ({"kind": "scripted", "script": "pursue", "other": "e", "lead_tme": 1}, "policy.lead_tme",
         "did you mean 'lead_time'"),
        ({"kind": "scripted", "script": "pursue", "other": "e", "lead_time": -1},
         "policy.lead_time", ">= 0"),
        ({"kind": "scripted", "script": "hold", "other": "e"}, "policy.other", "unknown key"),
        ({"kind": "scripted"}, "policy.script", "known: evade, goto_target, hold, pursue"),
        ({"kind": "scriptd", "script": "hold"}, "policy.kind", "did you mean 'scripted'"),
        ({"kind": "checkpoint"}, "policy.path", "missing required key"),
        ("hold", "policy", "must be a mapping"),
    ],
)  # fmt: skip
def test_invalid_sources_name_the_key(data: Any, key: str, message: str) -> None:
    with pytest.raises(SpecError) as error:
        policy_source(data)
    (problem,) = error.value.problems
    assert problem.key == key and message in problem.message, str(error.value)


def test_the_key_prefix_is_where_the_source_sits() -> None:
    with pytest.raises(SpecError, match=r"scenario\.agents\.1\.policy\.other"):
        policy_source(
            {"kind": "scripted", "script": "evade"}, key=("scenario", "agents", 1, "policy")
        )


def test_the_union_embeds_in_a_model() -> None:
    """``PolicySource`` as a field type: each kind validates to its model."""
    from pydantic import TypeAdapter

    from uavspec.policies.scripts.evade import EvadeConfig
    from uavspec.policies.sources import PolicySource

    adapter: TypeAdapter[Any] = TypeAdapter(PolicySource)
    evade = adapter.validate_python({"kind": "scripted", "script": "evade", "other": "pursuer"})
    assert isinstance(evade, EvadeConfig) and evade.margin == 4.0
    assert isinstance(
        adapter.validate_python({"kind": "checkpoint", "path": "a.pt"}), CheckpointSource
    )


def test_a_scripted_source_makes_its_script() -> None:
    spec = load_spec(PURSUIT, several_agents=True)
    source = policy_source(
        {"kind": "scripted", "script": "pursue", "other": "evader", "lead_time": 0.5}
    )
    policy = make_policy(
        source, agent="pursuer", facts=spec_facts(spec), base_dir=Path("."), seed=0
    )
    assert isinstance(policy, Pursue) and isinstance(policy, Policy)
    assert policy.config.lead_time == 0.5
    with pytest.raises(UavspecError, match="no agent named 'nobody'"):
        make_policy(source, agent="nobody", facts=spec_facts(spec), base_dir=Path("."), seed=0)


def test_a_checkpoint_drives_an_agent_of_its_sizes_and_refuses_others(tmp_path: Path) -> None:
    """A PPO checkpoint trained on the evader's view drives the evader (relative path from
    base_dir); one trained on a one-agent quadrotor spec has other sizes and is refused."""
    spec = load_spec(PURSUIT, several_agents=True)
    facts = spec_facts(spec)
    pursuer = make_policy(policy_source({"kind": "scripted", "script": "pursue", "other": "evader"}),
                          agent="pursuer", facts=facts, base_dir=tmp_path, seed=0)  # fmt: skip
    algo = AlgorithmSpec.model_validate(TINY_PPO)

    def view(num_envs: int, seed: int) -> GameAgentVectorEnv:
        return GameAgentVectorEnv(spec, "evader", {"pursuer": pursuer}, num_envs, seed=seed)

    result = train(algo, view, seed=0, logdir=tmp_path / "evader")
    source = policy_source({"kind": "checkpoint", "path": "evader/checkpoint.pt"})
    policy = make_policy(source, agent="evader", facts=facts, base_dir=tmp_path, seed=0)
    assert isinstance(policy, CheckpointPolicy) and isinstance(policy, Policy)
    assert result.checkpoint == tmp_path / "evader" / "checkpoint.pt"
    obs = np.random.default_rng(0).uniform(-1, 1, (5, facts["evader"].spaces.observation_size))
    actions = policy.act(obs.astype(np.float32))
    assert actions.shape == (5, 4) and np.all(np.abs(actions) <= 1.0)

    quickstart = uavspec.load_spec(SPECS / "quickstart.yaml")

    def one_agent(num_envs: int, seed: int) -> Any:
        return uavspec.make_vec_env(
            quickstart, num_envs, seed=seed, autoreset_mode=AutoresetMode.SAME_STEP
        )

    other = train(algo, one_agent, seed=0, logdir=tmp_path / "quickstart")
    size = facts["evader"].spaces.observation_size
    with pytest.raises(CompatibilityError, match=rf"size \d+, but agent 'evader' observes {size}"):
        make_policy(CheckpointSource(path=str(other.checkpoint)), agent="evader", facts=facts,
                    base_dir=Path("/nonexistent"), seed=0)  # fmt: skip
