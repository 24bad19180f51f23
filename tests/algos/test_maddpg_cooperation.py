"""MADDPG's centralised critics against independent DDPG on a cooperative task that needs them
(``specs/cooperation_toy.yaml``: a slow scout that sees a hidden goal and is paid only for a
fast follower that does not see it).

The two algorithm entries of the spec differ only in ``centralised``; each trains once on seed
0 (fixed before anything was measured) with the spec's own budget (60,000 game steps in 16
games, 2,500 updates) and plays 200 deterministic evaluation games. The team's win rate (the
follower within 1 m of the goal in 25 decisions) per training seed, 200 games each, measured
with these entries:

    seed       0     1     2     3     4     5     6     7     8     9    10    11
    MADDPG  .795  .435  .380  .715  .660  .520  .505  .335  .565  .670  .540  .625
    DDPG    .115  .485  .035  .130  .115  .125  .215  .330  .205  .115  .035  .185
    seed      12    13    14    15                                                  mean
    MADDPG  .565  .435  .370  .690                                                  .550
    DDPG    .410  .005  .230  .230                                                  .185

MADDPG's bound holds for every seed measured; DDPG's for 13 of the 16 (on seeds 1, 7 and 12
independent DDPG wins .33-.49, MADDPG .34-.57 on the same seeds). Seed 0 is MADDPG's best seed:
its margin here says nothing about the spread, the table does. The training is deterministic,
so the test fails only when the learners (or the random streams) change.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import uavspec
from uavspec.algos import algorithm_config, train
from uavspec.algos.maddpg.config import MADDPGConfig
from uavspec.envs.multi_vector import GameVectorEnv

SPEC = Path(__file__).resolve().parents[2] / "specs" / "cooperation_toy.yaml"
SEED = 0
WIN = "eval/win_rate/blue"
MADDPG_AT_LEAST = 0.30
"""Below every MADDPG seed measured (the lowest: 0.335)."""
DDPG_AT_MOST = 0.25
"""Above 13 of the 16 independent-DDPG seeds measured (the others: 0.33, 0.41 and 0.485)."""


def _config(spec: uavspec.Spec, label: str) -> MADDPGConfig:
    config = algorithm_config(next(a for a in spec.algorithms if a.label == label))
    assert isinstance(config, MADDPGConfig)
    return config


def _win_rate(spec: uavspec.Spec, label: str, tmp_path: Path) -> float:
    """The win rate of 200 deterministic evaluation games after the spec's budget."""
    config = _config(spec, label)

    def make(n: int, seed: int) -> Any:  # a game's vector env (train takes it as one)
        return GameVectorEnv(spec, n, seed=seed)

    result = train(config, make, seed=SEED, logdir=tmp_path / label,
                   eval_every=config.total_timesteps)  # fmt: skip
    return float(result.final_metrics[WIN])


def test_the_two_entries_differ_only_in_the_critics_inputs() -> None:
    spec = uavspec.load_spec(SPEC)
    one, other = (_config(spec, n).model_dump() for n in ("maddpg", "ddpg"))
    assert (one.pop("centralised"), other.pop("centralised")) == (True, False)
    assert (one.pop("name"), other.pop("name")) == ("maddpg", "ddpg")
    assert one == other


@pytest.mark.slow
def test_maddpg_finds_the_hidden_goal_and_independent_ddpg_does_not(tmp_path: Path) -> None:
    spec = uavspec.load_spec(SPEC)
    maddpg = _win_rate(spec, "maddpg", tmp_path)
    ddpg = _win_rate(spec, "ddpg", tmp_path)
    assert maddpg >= MADDPG_AT_LEAST, f"MADDPG wins {maddpg:.3f} < {MADDPG_AT_LEAST}"
    assert ddpg <= DDPG_AT_MOST, f"independent DDPG wins {ddpg:.3f} > {DDPG_AT_MOST}"
