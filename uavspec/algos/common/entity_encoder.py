"""A masked transformer encoder over a set of entities, and numerically safe masking.

Masked entities are not attended (a key mask), their features are zeroed on the way in and
their output embeddings are exactly zero, so a masked entity's features change no output. A row with every entity masked
gives zeros (never NaN): masks add a large negative *finite* number, never ``-inf``.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from uavspec.algos.common.nets import mlp


def mask_fill(dtype: torch.dtype) -> float:
    """The logit given to masked choices: ``finfo(dtype).min / 2``, finite, so a softmax over a
    row with no allowed choice is uniform (not NaN) and ``p · log p`` of a masked choice is 0."""
    return torch.finfo(dtype).min / 2


def masked_log_softmax(logits: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """``log softmax`` over the last axis of ``logits`` with choices where ``mask`` is False
    set to :func:`mask_fill` first; same shape. Masked entries are ~``-1.7e38`` (finite)."""
    return F.log_softmax(logits.masked_fill(~mask, mask_fill(logits.dtype)), dim=-1)


def masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean of ``x`` (B, N, D) over the entities where ``mask`` (B, N) is True: (B, D); zeros
    where no entity is."""
    keep = mask.unsqueeze(-1).to(x.dtype)
    return (x * keep).sum(dim=1) / keep.sum(dim=1).clamp(min=1.0)


class EncoderBlock(nn.Module):
    """A pre-norm transformer encoder block, ``x + MHA(LN x)`` then ``x + FF(LN x)``, masked.

    Weights are orthogonal (gain 1 for the attention projections), biases zero, all drawn
    from ``generator``.
    """

    def __init__(
        self, dim: int, heads: int, feedforward: int, activation: str, *, generator: torch.Generator
    ) -> None:
        super().__init__()
        if dim % heads:
            raise ValueError(f"dim must be a multiple of heads, but got dim={dim}, heads={heads}")
        self.heads = heads
        self.norm_attention = nn.LayerNorm(dim)
        self.qkv = nn.Linear(dim, 3 * dim)
        self.out = nn.Linear(dim, dim)
        for linear in (self.qkv, self.out):
            nn.init.orthogonal_(linear.weight, 1.0, generator=generator)
            nn.init.zeros_(linear.bias)
        self.norm_ff = nn.LayerNorm(dim)
        self.ff = mlp(dim, (feedforward,), dim, activation, generator=generator, out_gain=1.0)

    def forward(self, x: torch.Tensor, bias: torch.Tensor) -> torch.Tensor:
        """``x`` (B, N, D); ``bias`` (B, 1, 1, N) additive key mask (0 or :func:`mask_fill`):
        (B, N, D). A masked entity's row is computed but read by no other row."""
        b, n, d = x.shape
        qkv = self.qkv(self.norm_attention(x)).view(b, n, 3, self.heads, d // self.heads)
        q, k, v = qkv.permute(2, 0, 3, 1, 4)  # each (B, H, N, D/H)
        attended = F.scaled_dot_product_attention(q, k, v, attn_mask=bias)
        x = x + self.out(attended.transpose(1, 2).reshape(b, n, d))
        return x + self.ff(self.norm_ff(x))


class EntityEncoder(nn.Module):
    """Entities (B, N, F) and their mask (B, N) -> embeddings (B, N, D), zero where masked.

    ``embed``: a per-entity MLP (one hidden layer of D units) plus a learned *side* vector
    (own units ``[:units]`` vs enemies), then ``layers`` :class:`EncoderBlock` and a final
    LayerNorm. Own and enemy units share weights; the side vector tells them apart, so
    permuting enemies permutes their embeddings and leaves everything else unchanged.
    """

    def __init__(
        self,
        features: int,
        units: int,
        dim: int,
        heads: int,
        layers: int,
        feedforward: int,
        activation: str,
        *,
        generator: torch.Generator,
    ) -> None:
        super().__init__()
        self.units = units
        self.embed = mlp(features, (dim,), dim, activation, generator=generator, out_gain=1.0)
        self.side = nn.Parameter(torch.zeros(2, dim))
        nn.init.normal_(self.side, std=1.0 / math.sqrt(dim), generator=generator)
        self.blocks = nn.ModuleList(
            EncoderBlock(dim, heads, feedforward, activation, generator=generator)
            for _ in range(layers)
        )
        self.norm = nn.LayerNorm(dim)

    def forward(self, entities: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        n = entities.shape[1]
        side = torch.cat(
            [self.side[:1].expand(self.units, -1), self.side[1:].expand(n - self.units, -1)]
        )
        keep = mask.unsqueeze(-1)
        entities = torch.where(keep, entities, 0.0)  # NaN / inf features of masked ones: inert
        x = torch.where(keep, self.embed(entities) + side, 0.0)
        zero = torch.zeros((), dtype=x.dtype, device=x.device)
        bias = torch.where(mask, zero, mask_fill(x.dtype))[:, None, None, :]
        for block in self.blocks:
            x = block(x, bias)
        return torch.where(keep, self.norm(x), 0.0)
