"""DDPG hyperparameters (torch-free). Defaults: CleanRL ``ddpg_continuous_action.py``
(except ``learning_starts``: 5,000 rather than 25,000, like our SAC)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from uavspec.algos.common.config import OffPolicyConfig
from uavspec.algos.registry import ALGORITHM_CONFIGS


@ALGORITHM_CONFIGS.register("ddpg")
class DDPGConfig(OffPolicyConfig):
    """Deep Deterministic Policy Gradient (Lillicrap et al. 2016), CleanRL flavour."""

    kind: Literal["ddpg"] = "ddpg"
    policy_lr: float = Field(3e-4, gt=0, description="Actor Adam learning rate.")
    q_lr: float = Field(3e-4, gt=0, description="Critic Adam learning rate.")
    exploration_noise: float = Field(
        0.1, ge=0, description="Std of the Gaussian action noise [normalised action units]."
    )
