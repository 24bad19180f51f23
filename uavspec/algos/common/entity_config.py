"""The entity policy's hyperparameters (pydantic, torch-free): sizes of the attention encoder,
the optional LSTM and the heads of :class:`uavspec.algos.common.entity_nets.EntityActorCritic`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from uavspec.algos.common.config import Activation
from uavspec.spec.base import StrictModel


class EntityNetConfig(StrictModel):
    """A team policy over entities: a per-entity MLP embedding, ``encoder_layers`` masked
    self-attention blocks, masked mean-pools of own and enemy embeddings with a scalars MLP
    into a context, an optional LSTM cell over time, then the type, unit and target heads in
    sequence and a value head."""

    kind: Literal["entity_attention"] = Field(
        "entity_attention", description="Network family (the key of a future registry)."
    )
    embed_dim: int = Field(
        64, ge=4, le=1024, description="Width of every entity embedding and of the context."
    )
    attention_heads: int = Field(
        4, ge=1, le=64, description="Heads of each self-attention block (divide embed_dim)."
    )
    encoder_layers: int = Field(
        2, ge=0, le=16, description="Transformer encoder blocks (0: embeddings are pooled as is)."
    )
    feedforward: int = Field(
        128, ge=1, le=8192, description="Hidden units of each encoder block's feed-forward MLP."
    )
    lstm: int | None = Field(
        None,
        ge=1,
        le=4096,
        description="Hidden size of an LSTM cell over the context, step to step; None: no LSTM.",
    )
    head_hidden: tuple[int, ...] = Field(
        (64,),
        description="Hidden units of the type head and of the unit / target pointer queries.",
    )
    value_hidden: tuple[int, ...] = Field(
        (64, 64), description="Hidden units of the value head V(context)."
    )
    activation: Activation = Field("relu", description="Activation of every MLP.")

    @model_validator(mode="after")
    def _heads_divide_width(self) -> EntityNetConfig:
        if self.embed_dim % self.attention_heads:
            raise ValueError(
                "embed_dim must be a multiple of attention_heads, but got "
                f"embed_dim={self.embed_dim}, attention_heads={self.attention_heads}"
            )
        for name in ("head_hidden", "value_hidden"):
            sizes = getattr(self, name)
            if any(not 1 <= n <= 8192 for n in sizes):
                raise ValueError(f"{name} must hold sizes in [1, 8192], but got {name}={sizes}")
        return self
