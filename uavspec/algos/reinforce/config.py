"""REINFORCE hyperparameters (torch-free). Williams (1992); defaults are ours."""

from __future__ import annotations

from typing import ClassVar, Literal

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

    The paper's variant (Sujecki & Frąszczak 2026, Sec. 2.6: ``L = E[log π(a_t|s_t) R_t]``
    with "dynamic exploration") is ``baseline: none``, ``norm_adv: false`` and
    ``std_schedule: learned``; see ``std_schedule`` for why that reading.
    """

    learns_in_games: ClassVar[bool] = False
    """It resets every env at each iteration, so it cannot share games with other learners."""

    kind: Literal["reinforce"] = "reinforce"
    learning_rate: float = Field(1e-3, gt=0, description="Adam learning rate.")
    num_envs: int = Field(16, ge=1, description="Parallel envs = episodes per update.")
    max_steps: int = Field(
        1000, ge=1, description="Env steps per episode at most; longer episodes are cut there."
    )
    num_episodes: int | None = Field(
        None, ge=1, description="Budget in training episodes; null: total_timesteps only."
    )
    std: float = Field(0.5, gt=0, description="Initial policy std [normalised action units].")
    std_schedule: Schedule | Literal["learned"] = Field(
        "fixed",
        description="How std moves over training: fixed (std), linear or exponential from "
        "std to std_final over the budget, or learned (a state-independent log-std parameter "
        "initialised at log(std) at the start of every stage and trained by the policy "
        "gradient). `learned` is our reading of the paper's 'dynamic exploration': its tables "
        "report an exploration within 1 % of the set std, below it in stages 1-2 and above it "
        "in stage 3, which a decaying schedule cannot give and a learned std can.",
    )
    std_final: float = Field(
        0.1,
        gt=0,
        description="Std at the end of training (linear and exponential) [normalised action "
        "units].",
    )
    baseline: Literal["none", "mean", "value"] = Field(
        "value",
        description="Subtracted from returns: none (the paper's R_t), the batch mean return, "
        "or a learned V(s).",
    )
    value_lr: float = Field(1e-3, gt=0, description="Adam learning rate of the value baseline.")
    norm_adv: bool = Field(False, description="Normalise the advantages of each batch.")
    max_grad_norm: float = Field(1.0, gt=0, description="Clip the global L2 gradient norm to this.")
    log_grad_variance: bool = Field(
        True,
        description="Log losses/grad_variance and losses/grad_snr per update (one extra "
        "backward pass per episode; needs num_envs >= 2).",
    )
    normalize_obs: bool = Field(False, description="Running mean/std observation normalisation.")
    obs_clip: float = Field(10.0, gt=0, description="Clip normalised observations to ±this [std].")
