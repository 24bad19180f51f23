"""PPO hyperparameters (torch-free).

Defaults follow CleanRL ``ppo_continuous_action.py`` except the batch shape, which is made for
natively batched envs: 32 envs x 64 steps = 2,048 samples per iteration (CleanRL: 1 x 2,048),
4 minibatches of 512 (CleanRL: 32 of 64) and 4 epochs (CleanRL: 10), i.e. 16 gradient steps per
iteration instead of 320. Against SB3's PPO set up the same way (``runners/bench_train.py``,
``reports/bench/train.md``) the two are close: a matched configuration learns the quickstart
task in about the same samples and wall-clock time.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from uavspec.algos.common.config import AlgorithmConfig
from uavspec.algos.registry import ALGORITHM_CONFIGS


@ALGORITHM_CONFIGS.register("ppo")
class PPOConfig(AlgorithmConfig):
    """Proximal Policy Optimisation (Schulman et al. 2017) with a diagonal Gaussian policy.

    One iteration collects ``num_steps`` steps from each of ``num_envs`` envs (the batch), then
    runs ``update_epochs`` passes over it in ``num_minibatches`` shuffled minibatches.
    """

    kind: Literal["ppo"] = "ppo"
    num_envs: int = Field(32, ge=1, description="Parallel envs in the vector env (CleanRL: 1).")
    learning_rate: float = Field(3e-4, gt=0, description="Adam learning rate (actor and critic).")
    num_steps: int = Field(64, ge=1, description="Env steps per env per rollout (CleanRL: 2048).")
    anneal_lr: bool = Field(True, description="Decay the learning rate linearly to 0.")
    gae_lambda: float = Field(0.95, ge=0, le=1, description="GAE λ.")
    num_minibatches: int = Field(4, ge=1, description="Minibatches per epoch (CleanRL: 32).")
    update_epochs: int = Field(4, ge=1, description="Passes over each batch (CleanRL: 10).")
    norm_adv: bool = Field(True, description="Normalise advantages per minibatch.")
    clip_coef: float = Field(0.2, gt=0, description="Surrogate clip ε: ratio kept in [1-ε, 1+ε].")
    dual_clip: float | None = Field(
        None,
        gt=1,
        description="Dual-clip bound τ > 1 (Ye et al. 2020, who use 3; Song et al. 2023's "
        "clip2-PPO, Eq. 5, with τ > 1 + ε): for A < 0 the per-sample loss is at most -τ·A, so a "
        "bad action whose ratio grew past τ adds a bounded loss and no gradient. Default null: "
        "off, standard clipped PPO (CleanRL).",
    )
    clip_vloss: bool = Field(True, description="Clip value updates to ±clip_coef (CleanRL).")
    ent_coef: float = Field(0.0, ge=0, description="Entropy bonus weight in the loss [per nat].")
    vf_coef: float = Field(0.5, ge=0, description="Value loss weight in the loss.")
    max_grad_norm: float = Field(0.5, gt=0, description="Clip the global L2 gradient norm to this.")
    target_kl: float | None = Field(
        None, gt=0, description="Stop the epochs once approx. KL exceeds this; null: never."
    )
    normalize_obs: bool = Field(True, description="Running mean/std observation normalisation.")
    normalize_reward: bool = Field(
        True, description="Scale rewards by the running std of the discounted return."
    )
    obs_clip: float = Field(10.0, gt=0, description="Clip normalised observations to ±this [std].")
    reward_clip: float = Field(10.0, gt=0, description="Clip normalised rewards to ±this [std].")
    log_std_init: float = Field(0.0, description="Initial log std of the policy [ln(action)].")

    @property
    def batch_size(self) -> int:
        return self.num_envs * self.num_steps

    @property
    def minibatch_size(self) -> int:
        return self.batch_size // self.num_minibatches

    @model_validator(mode="after")
    def _minibatches_fit(self) -> PPOConfig:
        if self.num_minibatches > self.batch_size:
            raise ValueError(
                "num_minibatches must be <= num_envs * num_steps, but got "
                f"num_minibatches={self.num_minibatches}, batch={self.batch_size}"
            )
        return self
