"""SAC hyperparameters (torch-free). Defaults: CleanRL ``sac_continuous_action.py``."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from uavspec.algos.common.config import OffPolicyConfig
from uavspec.algos.registry import ALGORITHM_CONFIGS


@ALGORITHM_CONFIGS.register("sac")
class SACConfig(OffPolicyConfig):
    """Soft Actor-Critic (Haarnoja et al. 2018) with automatic entropy tuning; with
    ``value_network`` the original SAC ("SAC v1", arXiv 1801.01290) with a state-value net."""

    kind: Literal["sac"] = "sac"
    alpha: float = Field(0.2, gt=0, description="Entropy temperature α (initial if autotune).")
    autotune: bool = Field(True, description="Learn α so the entropy tracks target_entropy.")
    target_entropy: float | None = Field(
        None, description="Target policy entropy [nats]; null: -action_size (SAC paper)."
    )
    alpha_lr: float | None = Field(
        None, gt=0, description="Adam learning rate of log α; null: q_lr (CleanRL)."
    )
    target_network_frequency: int = Field(
        1,
        ge=1,
        description="Gradient steps between Polyak updates of the target critics (of the "
        "target V with value_network).",
    )
    value_network: bool = Field(
        False,
        description="SAC v1 (Haarnoja et al. 2018, arXiv 1801.01290): a state-value net V "
        "(critic.hidden/activation) with a Polyak target V' (tau, target_network_frequency); "
        "the twin Q regress to reward_scale r + γ (1 - terminated) V'(s') (no target Q nets) and "
        "V to min_i Q_i(s, a) - α log π(a|s), a ~ π(·|s). v1 has a fixed temperature: set "
        "autotune: false (alpha, or reward_scale as v1's reward scale, then sets it).",
    )
    value_lr: float | None = Field(
        None, gt=0, description="Adam learning rate of V with value_network; null: q_lr."
    )
