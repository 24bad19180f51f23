"""MADDPG hyperparameters (torch-free).

Defaults are those of the original code (openai/maddpg, ``train.py``: batch 1024, buffer
1e6, tau 0.01, Adam lr 1e-2 for actors and critics, 2 x 64 ReLU MLPs, gamma 0.95, an update
every 100 steps, gradient norms clipped at 0.5, the actor regulariser 1e-3 x mean(pre-tanh²)).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from uavspec.algos.common.config import NetConfig, net
from uavspec.algos.independent.config import GameAlgorithmConfig, check_role_names
from uavspec.algos.registry import ALGORITHM_CONFIGS
from uavspec.spec.base import StrictModel


class MADDPGRole(StrictModel):
    """Who a role controls; its agents learn with MADDPG."""

    agents: tuple[str, ...] | None = Field(
        None, min_length=1, description="The agents (scenario names) this role controls."
    )
    team: str | None = Field(None, description="Or: every agent of this team.")
    share_parameters: bool = Field(
        True,
        description="One actor for all the role's agents (each agent keeps its own critic); "
        "false: one actor per agent (members named `<role>.<agent>`).",
    )

    @model_validator(mode="after")
    def _one_of(self) -> MADDPGRole:
        if (self.agents is None) == (self.team is None):
            raise ValueError("a role names either `agents` or a `team`")
        return self


@ALGORITHM_CONFIGS.register("maddpg")
class MADDPGConfig(GameAlgorithmConfig):
    """Multi-Agent DDPG (Lowe et al. 2017): decentralised deterministic actors trained with
    one centralised critic per agent, Q_i(o_1..o_M, a_1..a_M), in the same games."""

    kind: Literal["maddpg"] = "maddpg"
    roles: dict[str, MADDPGRole] | None = Field(
        None,
        description="Role name -> the agents it controls (all learn); null: every agent is a "
        "role of its own, named after it.",
    )
    gamma: float = Field(0.95, gt=0, le=1, description="Discount factor per decision (0.95).")
    tau: float = Field(
        0.01, gt=0, le=1, description="Polyak factor of the targets per update (0.01)."
    )
    batch_size: int = Field(1024, ge=1, description="Joint transitions per gradient step (1024).")
    buffer_size: int = Field(
        1_000_000, ge=1, description="Replay capacity [joint transitions] (1e6)."
    )
    actor_lr: float = Field(1e-2, gt=0, description="Actor Adam learning rate (1e-2).")
    critic_lr: float = Field(1e-2, gt=0, description="Critic Adam learning rate (1e-2).")
    actor: NetConfig = Field(
        default_factory=lambda: net((64, 64), "relu"), description="Actor network (2 x 64 ReLU)."
    )
    critic: NetConfig = Field(
        default_factory=lambda: net((64, 64), "relu"),
        description="Critic network of each agent (2 x 64 ReLU).",
    )
    learning_starts: int = Field(
        25_600,
        ge=0,
        description="Game steps (summed over the games) of uniform random actions before "
        "learning starts; the original waits for batch_size x max episode length "
        "(1024 x 25) transitions.",
    )
    train_every: int = Field(
        100,
        ge=1,
        description="Game steps (summed over the games) between training phases (100, as the "
        "original code).",
    )
    gradient_steps: int = Field(
        1, ge=1, description="Gradient steps per agent per training phase (1)."
    )
    exploration_noise: float = Field(
        0.1,
        ge=0,
        description="Std of the Gaussian noise on the tanh action [normalised action units] "
        "(continuous actions; the original samples Gumbel-softmax for discrete ones).",
    )
    gumbel_temperature: float = Field(
        1.0,
        gt=0,
        description="Temperature of the straight-through Gumbel-softmax of a tuple action's "
        "goal head (1.0, the original code's).",
    )
    action_reg: float = Field(
        1e-3,
        ge=0,
        description="Weight of mean(pre-tanh action²) in the actor loss, the goal logits "
        "included for a tuple action (1e-3, the original).",
    )
    max_grad_norm: float | None = Field(
        0.5, gt=0, description="Gradient norm clip of actors and critics (0.5); null: none."
    )
    shared_reward: bool = Field(
        False, description="Every critic learns the sum of all agents' rewards (cooperation)."
    )
    centralised: bool = Field(
        True,
        description="Critics see every agent's observation and action; false: each critic "
        "sees only its own (independent DDPG learners through the same code).",
    )

    @model_validator(mode="after")
    def _names(self) -> MADDPGConfig:
        check_role_names(self.roles or {})
        return self


__all__ = ["MADDPGConfig", "MADDPGRole"]
