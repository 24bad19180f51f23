"""Hyperparameter models shared by every algorithm config (pydantic, torch-free).

Defaults follow CleanRL (``cleanrl/<algo>_continuous_action.py``) unless a field says otherwise.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from uavspec.spec.base import StrictModel

Activation = Literal["relu", "tanh", "elu", "silu"]


class NetConfig(StrictModel):
    """A multilayer perceptron: fully connected hidden layers, one activation after each."""

    hidden: tuple[int, ...] = Field(
        (64, 64), min_length=1, description="Units per hidden layer, input side first."
    )
    activation: Activation = Field("tanh", description="Activation after each hidden layer.")


def net(hidden: tuple[int, ...], activation: Activation) -> NetConfig:
    """A :class:`NetConfig` default (for ``Field(default_factory=...)``)."""
    return NetConfig(hidden=hidden, activation=activation)


class AlgorithmConfig(StrictModel):
    """Fields every algorithm has. Subclasses add ``kind: Literal[...]`` and their own fields.

    ``torch_threads`` fixes ``torch.set_num_threads``: numbers are identical run to run only
    with the same thread count (and device), so it is part of the config.
    """

    name: str | None = Field(None, description="Unique name in the study; default: kind.")
    total_timesteps: int = Field(
        1_000_000, ge=1, description="Training budget in env steps, summed over the envs."
    )
    num_envs: int = Field(1, ge=1, description="Parallel envs in the vector env.")
    gamma: float = Field(0.99, gt=0, le=1, description="Discount factor per decision step.")
    actor: NetConfig = Field(
        default_factory=lambda: net((64, 64), "tanh"), description="Policy network."
    )
    critic: NetConfig = Field(
        default_factory=lambda: net((64, 64), "tanh"), description="Value network."
    )
    device: Literal["auto", "cpu", "cuda"] = Field(
        "cpu", description="Torch device used by `uavspec train` (auto: cuda if available)."
    )
    torch_threads: int = Field(
        1, ge=1, le=256, description="torch.set_num_threads while training (determinism)."
    )
    obs_norm_carry_count: float = Field(
        10_000,
        gt=0,
        description="With normalize_obs and init_from: cap the carried observation statistics "
        "at this many samples, so the new task's observations dominate after about as many "
        "[samples, summed over the envs].",
    )
    obs_norm_carry_var_floor: float = Field(
        1e-2,
        ge=0,
        description="With normalize_obs and init_from: raise each carried observation variance "
        "to at least this [(observation unit)^2].",
    )
    eval_episodes: int = Field(
        0,
        ge=0,
        description="Deterministic evaluation episodes at each `eval_every`, on a separate env; "
        "0: report the recent training episodes instead.",
    )

    @property
    def label(self) -> str:
        kind = getattr(self, "kind", type(self).__name__)
        return self.name or str(kind)


class OffPolicyConfig(AlgorithmConfig):
    """Replay-buffer fields shared by SAC and DDPG (CleanRL defaults).

    Update-to-data ratio = ``gradient_steps / (train_freq * num_envs)`` gradient steps per
    env transition.
    """

    buffer_size: int = Field(1_000_000, ge=1, description="Replay capacity [transitions].")
    batch_size: int = Field(256, ge=1, description="Transitions per gradient step.")
    tau: float = Field(
        0.005, gt=0, le=1, description="Polyak factor of the targets per update (1: copy)."
    )
    learning_starts: int = Field(
        5_000, ge=0, description="Env steps of uniform random actions before learning starts."
    )
    train_freq: int = Field(1, ge=1, description="Vector-env steps between training phases.")
    gradient_steps: int = Field(1, ge=1, description="Gradient steps per training phase.")
    policy_frequency: int = Field(
        2, ge=1, description="Critic steps per actor step (delayed actor update, CleanRL)."
    )
    policy_lr: float = Field(3e-4, gt=0, description="Actor Adam learning rate.")
    q_lr: float = Field(1e-3, gt=0, description="Critic Adam learning rate.")
    reward_scale: float = Field(1.0, gt=0, description="Factor on rewards in the TD target.")
    log_every: int = Field(
        1_000, ge=1, description="Env steps between metric lines (one training iteration)."
    )
    actor: NetConfig = Field(
        default_factory=lambda: net((256, 256), "relu"), description="Policy network."
    )
    critic: NetConfig = Field(
        default_factory=lambda: net((256, 256), "relu"), description="Q network (each of them)."
    )
