"""Hyperparameters of PPO over the fleet game's entity policy (torch-free).

``dual_clip`` None is Song et al. (2023)'s *clip* (PPO's clipped surrogate); a bound τ > 1 + ε
is their *clip2* (Eq. 5: for A < 0 the ratio term is bounded by τ; Ye et al. 2020's dual-clip).
One round plays ``games`` games to their end (the learner on red, each game against the
opponent the self-play section drew for it), then runs ``update_epochs`` passes over every
decision step of them in ``num_minibatches`` shuffled minibatches.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from uavspec.algos.common.entity_config import EntityNetConfig
from uavspec.spec.base import StrictModel


class FleetPPO(StrictModel):
    """PPO with masked sequential heads over entities (clip or clip2)."""

    rounds: int = Field(40, ge=1, le=100_000, description="Self-play rounds (update after each).")
    games: int = Field(64, ge=2, le=65_536, description="Games per round (the batch of games).")
    learning_rate: float = Field(3e-4, gt=0, le=1, description="Adam learning rate.")
    anneal_lr: bool = Field(
        False, description="Decay the learning rate linearly to 0 over the rounds."
    )
    gamma: float = Field(0.99, gt=0, le=1, description="Discount per decision step.")
    gae_lambda: float = Field(0.95, ge=0, le=1, description="GAE λ.")
    update_epochs: int = Field(4, ge=1, le=100, description="Passes over each round's samples.")
    num_minibatches: int = Field(4, ge=1, le=4096, description="Minibatches per pass.")
    clip_coef: float = Field(0.2, gt=0, lt=1, description="Surrogate clip ε.")
    dual_clip: float | None = Field(
        None,
        description="clip2's bound τ on the ratio term for A < 0 (Song et al. 2023, Eq. 5); "
        "None: plain clip. Must exceed 1 + clip_coef.",
    )
    norm_adv: bool = Field(True, description="Normalise advantages per minibatch.")
    ent_coef: float = Field(0.01, ge=0, le=10, description="Entropy bonus weight.")
    vf_coef: float = Field(0.5, ge=0, le=100, description="Value loss weight.")
    clip_vloss: bool = Field(False, description="Clip the value update as CleanRL does.")
    max_grad_norm: float = Field(0.5, gt=0, le=1e3, description="Global gradient-norm clip.")
    torch_threads: int = Field(1, ge=1, le=256, description="torch.set_num_threads (determinism).")
    net: EntityNetConfig = Field(default_factory=EntityNetConfig, description="The team policy.")

    @model_validator(mode="after")
    def _dual_clip_above_clip(self) -> FleetPPO:
        if self.dual_clip is not None and self.dual_clip <= 1.0 + self.clip_coef:
            raise ValueError(
                f"dual_clip must be > 1 + clip_coef = {1.0 + self.clip_coef}, but got "
                f"dual_clip={self.dual_clip}"
            )
        return self
