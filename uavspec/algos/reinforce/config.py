"""REINFORCE hyperparameters (torch-free). Williams (1992); defaults are ours."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from uavspec.algos.common.config import AlgorithmConfig
from uavspec.algos.common.schedules import Schedule
from uavspec.algos.registry import ALGORITHM_CONFIGS


@ALGORITHM_CONFIGS.register("reinforce")
class ReinforceConfig(AlgorithmConfig):
    """Monte-Carlo policy gradient over whole episodes.

    One iteration resets the ``num_envs`` envs and runs one episode in each (at most
    ``max_steps`` steps): ``num_envs`` is the number of episodes per update. Training stops at
    ``total_timesteps`` env steps or ``num_episodes`` episodes, whichever comes first.
    The policy is Gaussian with a state-independent std that follows ``std_schedule``.
    """

    kind: Literal["reinforce"] = "reinforce"
    learning_rate: float = Field(1e-3, gt=0, description="Adam learning rate.")
    num_envs: int = Field(16, ge=1, description="Parallel envs = episodes per update.")
    max_steps: int = Field(
        1000, ge=1, description="Steps per episode at most; longer episodes are cut there."
    )
    num_episodes: int | None = Field(
        None, ge=1, description="Budget in training episodes; null: total_timesteps only."
    )
    std: float = Field(0.5, gt=0, description="Initial policy std [normalised action units].")
    std_schedule: Schedule = Field("fixed", description="How std moves towards std_final.")
    std_final: float = Field(0.1, gt=0, description="Std at the end of training.")
    baseline: Literal["none", "mean", "value"] = Field(
        "value",
        description="Subtracted from returns: none, the batch mean return, or a learned V(s).",
    )
    value_lr: float = Field(1e-3, gt=0, description="Adam learning rate of the value baseline.")
    norm_adv: bool = Field(False, description="Normalise the advantages of each batch.")
    max_grad_norm: float = Field(1.0, gt=0, description="Global gradient norm clip.")
    normalize_obs: bool = Field(False, description="Running mean/std observation normalisation.")
    obs_clip: float = Field(10.0, gt=0, description="Clip normalised observations to ±this.")
